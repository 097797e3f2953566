#include "gae.h"

#include <memory>
#include <stdexcept>

namespace fishrl::ppo {

GaeResult gae(std::span<const float> rewards, std::span<const float> values,
              std::span<const float> next_values, std::span<const bool> terminated,
              std::span<const bool> ended, double gamma, double lambda) {
  const size_t T = rewards.size();
  if (values.size() != T || next_values.size() != T || terminated.size() != T || ended.size() != T)
    throw std::invalid_argument("gae: all inputs need the same length");
  GaeResult out;
  out.advantages.resize(T);
  out.returns.resize(T);
  double last = 0;  // A_{t+1}
  for (size_t k = T; k-- > 0;) {
    const double not_term = terminated[k] ? 0.0 : 1.0;
    const double not_end = ended[k] ? 0.0 : 1.0;
    const double delta = rewards[k] + gamma * not_term * next_values[k] - values[k];
    last = delta + gamma * lambda * not_end * last;
    out.advantages[k] = float(last);
    out.returns[k] = float(last + values[k]);
  }
  return out;
}

GaeResult gae_fragment(std::span<const float> rewards, std::span<const float> values, float bootstrap_value,
                       bool terminated, double gamma, double lambda) {
  const size_t T = rewards.size();
  if (values.size() != T) throw std::invalid_argument("gae_fragment: rewards and values differ in length");
  std::vector<float> next(T);
  for (size_t t = 0; t + 1 < T; ++t) next[t] = values[t + 1];
  // std::vector<bool> has no contiguous storage for a span; plain bool arrays do.
  std::unique_ptr<bool[]> term(new bool[T]()), ended(new bool[T]());
  if (T) {
    next[T - 1] = terminated ? 0.f : bootstrap_value;
    term[T - 1] = terminated;
    ended[T - 1] = true;  // A_T = 0 either way: nothing after the fragment's last step is in this sum
  }
  return gae(rewards, values, next, {term.get(), T}, {ended.get(), T}, gamma, lambda);
}

}  // namespace fishrl::ppo
