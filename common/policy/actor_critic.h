// The actor-critic module (LibTorch): one definition for the learner (training) and the worker (inference).
// Include only from TUs that already pay for <torch/torch.h>; daemons use policy_runtime.h instead.
//
// Input: a window of the last K raw observations, oldest first and LEFT-aligned: obs_seq[n, 0..len-1] are the
// episode's last len observations (obs_seq[n, len-1] is the current one), positions len..K-1 are padding (any
// finite value; they are zeroed after normalisation and never reach the output). K = 1 for the MLP.
//
// Observation normalisation lives in the module as buffers (obs_mean, obs_var, obs_count) so it ships with
// the weights: o_n = clamp((o - mean) / sqrt(var + 1e-8), -obs_clip, obs_clip). The learner sets the buffers.
//
// Transformer: o_n -> Linear(D, d_model) + learned embedding of the observation's age (0 = current) ->
// post-LN TransformerEncoder (dropout 0) with a float causal mask (0 / -inf; bool masks are ignored in
// LibTorch 1.13). With left alignment the causal mask alone keeps padding away from the real tokens: token i
// sees tokens <= i, and every padded token sits after every real one; each token sees itself, so no row of
// the softmax is all -inf. The output is the encoder state at position len-1.
//
// Policy: Gaussian over a pre-squash variable u with state-independent log-std; the applied action is
//   a = mid + half * tanh(u)          (TANH, log-prob includes -sum log(half * (1 - tanh(u)^2)))
//   a = mid + half * clamp(u, -1, 1)  (CLIP, log-prob is that of the unclipped u, as CleanRL/baselines)
// with mid = (high + low) / 2 and half = (high - low) / 2. Frames store u (raw_action) so that the learner
// recomputes exactly the worker's log-prob.
#pragma once
#include <torch/torch.h>

#include <string>
#include <vector>

#include "config.pb.h"

namespace fishrl::policy {

struct PolicyOut {
  torch::Tensor mean;   // [N, A] mean of u
  torch::Tensor value;  // [N]
};

// A trunk maps a window to a feature vector: MLP (current observation only) or transformer.
class TrunkImpl : public torch::nn::Module {
 public:
  TrunkImpl(const PolicyConfig& cfg, int obs_dim);
  // x_n: normalised, padding zeroed [N, K, D]; lengths [N] int64. Returns [N, features()].
  torch::Tensor forward(const torch::Tensor& x_n, const torch::Tensor& lengths);
  // Transformer only: the encoder's output at every position [N, K, d_model] (for the mask tests).
  torch::Tensor encode_all(const torch::Tensor& x_n, const torch::Tensor& lengths);
  int features() const { return features_; }

 private:
  bool transformer_;
  int features_;
  int context_;
  torch::nn::Sequential mlp_{nullptr};
  torch::nn::Linear embed_{nullptr};
  torch::nn::Embedding age_{nullptr};
  torch::nn::TransformerEncoder encoder_{nullptr};
  torch::Tensor causal_;  // [K, K] float, 0 on/below the diagonal, -inf above (not a buffer: derived)
};
TORCH_MODULE(Trunk);

class ActorCriticImpl : public torch::nn::Module {
 public:
  ActorCriticImpl(const PolicyConfig& cfg, int obs_dim, int act_dim, std::vector<float> low,
                  std::vector<float> high);

  int context() const { return context_; }
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  const std::string& architecture() const { return architecture_; }

  PolicyOut forward(const torch::Tensor& obs_seq, const torch::Tensor& lengths);

  torch::Tensor normalize(const torch::Tensor& obs_seq, const torch::Tensor& lengths) const;  // [N, K, D]
  torch::Tensor log_prob(const torch::Tensor& mean, const torch::Tensor& raw) const;          // [N]
  // Entropy of the Gaussian over u (closed form; independent of the state). With TANH the squashed
  // distribution has no closed-form entropy; the Gaussian one is what is reported and regularised.
  torch::Tensor entropy(const torch::Tensor& mean) const;  // [N]
  torch::Tensor squash(const torch::Tensor& u) const;      // u -> action in the box
  torch::Tensor std() const { return log_std.exp(); }

  void set_obs_stats(const std::vector<double>& mean, const std::vector<double>& var, double count);
  void set_log_std(double value);

  // Weights <-> self-checking blob (see weights_blob.h).
  std::string to_blob();
  void load_blob(const std::string& blob);  // throws std::runtime_error

  Trunk actor{nullptr}, critic{nullptr};  // critic is null when shared_trunk
  torch::nn::Linear actor_head{nullptr}, critic_head{nullptr};
  torch::Tensor log_std;                       // parameter [A]
  torch::Tensor obs_mean, obs_var, obs_count;  // buffers [D], [D], [1] (float32, float32, float64)

 private:
  int obs_dim_, act_dim_, context_;
  bool tanh_;
  double obs_clip_;
  double obs_std_min_;
  torch::Tensor mid_, half_, log_half_sum_;
  std::string architecture_;
};
TORCH_MODULE(ActorCritic);

// Builds [N, K, D] windows + lengths from a single sequence of observations (rows, oldest first):
// the window for row t holds rows max(0, t-K+1)..t. Used by the learner; the runtime keeps its own ring.
void fill_window(const float* rows, int n_rows, int end_row, int K, int D, float* out_window,
                 int64_t* out_len);

}  // namespace fishrl::policy
