#include "ppo_update.h"

#include <cmath>
#include <limits>

namespace fishrl::ppo {

MinibatchOut minibatch_forward(policy::ActorCritic& net, const torch::Tensor& obs_seq,
                               const torch::Tensor& lengths, const torch::Tensor& first,
                               const torch::Tensor& count, const torch::Tensor& offset,
                               const torch::Tensor& idx) {
  if (!first.defined())
    return {net->forward(obs_seq.index_select(0, idx), lengths.index_select(0, idx)), idx};
  auto len = lengths.index_select(0, idx);
  const int64_t n = idx.size(0), S = len.max().item<int64_t>();  // right padding beyond S is not needed
  auto out = net->forward_sequence(obs_seq.index_select(0, idx).narrow(1, 0, S), len);
  const int64_t A = out.mean.size(2);
  std::vector<int64_t> pos, frames;
  auto ix = idx.accessor<int64_t, 1>();
  auto fi = first.accessor<int64_t, 1>(), ct = count.accessor<int64_t, 1>(),
       of = offset.accessor<int64_t, 1>();
  for (int64_t r = 0; r < n; ++r) {
    const int64_t u = ix[r];
    for (int64_t k = 0; k < ct[u]; ++k) pos.push_back(r * S + fi[u] + k), frames.push_back(of[u] + k);
  }
  auto p = torch::tensor(pos, torch::kLong);
  return {{out.mean.reshape({n * S, A}).index_select(0, p), out.value.reshape({n * S}).index_select(0, p)},
          torch::tensor(frames, torch::kLong)};
}

UpdateStats ppo_update(policy::ActorCritic& net, torch::optim::Adam& opt, const PpoBatch& b,
                       const PpoConfig& cfg, double lr, at::Generator& gen) {
  UpdateStats st;
  const int64_t B = b.log_prob.size(0), U = b.obs_seq.size(0);  // frames, units
  st.frames = uint64_t(B);
  st.learning_rate = lr;
  if (B == 0) return st;

  // Learning rate for this iteration (the caller anneals it).
  for (auto& group : opt.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);

  const int64_t n_mb = std::min<int64_t>(cfg.num_minibatches(), U);
  const int64_t mb_size = (U + n_mb - 1) / n_mb;
  const double clip = cfg.clip_coef();
  net->train();

  bool first = true;
  for (uint32_t epoch = 0; epoch < cfg.update_epochs(); ++epoch) {
    auto perm = torch::randperm(U, gen, torch::TensorOptions().dtype(torch::kLong));
    double sum_pg = 0, sum_v = 0, sum_ent = 0, sum_okl = 0, sum_kl = 0, sum_cf = 0, sum_gn = 0;
    int count = 0;
    double last_kl = 0;
    for (int64_t start = 0; start < U; start += mb_size) {
      auto mb = minibatch_forward(net, b.obs_seq, b.lengths, b.first, b.count, b.offset,
                                  perm.slice(0, start, std::min(start + mb_size, U)));
      const auto& out = mb.out;
      const auto& idx = mb.frames;
      auto new_logp = net->log_prob(out.mean, b.raw_action.index_select(0, idx));
      auto entropy = net->entropy(out.mean);
      auto logratio = new_logp - b.log_prob.index_select(0, idx);
      auto ratio = logratio.exp();

      double okl, kl, cf;
      {
        torch::NoGradGuard ng;
        okl = (-logratio).mean().item<double>();
        kl = ((ratio - 1) - logratio).mean().item<double>();
        cf = ((ratio - 1.0).abs() > clip).to(torch::kFloat).mean().item<double>();
        if (first) st.first_minibatch_max_abs_ratio_minus_1 = (ratio - 1.0).abs().max().item<double>();
      }
      first = false;

      auto adv = b.advantage.index_select(0, idx);
      if (cfg.norm_adv() && adv.size(0) > 1) adv = (adv - adv.mean()) / (adv.std() + 1e-8);

      auto pg_loss = torch::max(-adv * ratio, -adv * torch::clamp(ratio, 1 - clip, 1 + clip)).mean();

      auto ret = b.ret.index_select(0, idx);
      torch::Tensor v_loss;
      if (cfg.clip_vloss()) {
        auto old_v = b.value.index_select(0, idx);
        auto v_unclipped = (out.value - ret).pow(2);
        auto v_clipped = (old_v + torch::clamp(out.value - old_v, -clip, clip) - ret).pow(2);
        v_loss = 0.5 * torch::max(v_unclipped, v_clipped).mean();
      } else {
        v_loss = 0.5 * (out.value - ret).pow(2).mean();
      }
      auto ent = entropy.mean();
      auto loss = pg_loss - cfg.ent_coef() * ent + cfg.vf_coef() * v_loss;

      opt.zero_grad();
      loss.backward();
      const double gn = torch::nn::utils::clip_grad_norm_(net->parameters(), cfg.max_grad_norm());
      opt.step();

      sum_pg += pg_loss.item<double>();
      sum_v += v_loss.item<double>();
      sum_ent += ent.item<double>();
      sum_okl += okl, sum_kl += kl, sum_cf += cf, sum_gn += gn;
      last_kl = kl;
      ++count;
    }
    st.policy_loss = sum_pg / count;
    st.value_loss = sum_v / count;
    st.entropy = sum_ent / count;
    st.old_approx_kl = sum_okl / count;
    st.approx_kl = sum_kl / count;
    st.clipfrac = sum_cf / count;
    st.grad_norm = sum_gn / count;
    st.epochs_run = int(epoch) + 1;
    if (cfg.target_kl() > 0 && last_kl > cfg.target_kl()) break;
  }

  // explained_variance = 1 - Var(R - V_old) / Var(R) (NaN when Var(R) = 0), as CleanRL.
  {
    const double var_r = b.ret.var(/*unbiased=*/false).item<double>();
    st.explained_variance = var_r == 0
                                ? std::numeric_limits<double>::quiet_NaN()
                                : 1.0 - (b.ret - b.value).var(/*unbiased=*/false).item<double>() / var_r;
  }
  st.action_std_mean = net->std().mean().item<double>();
  net->eval();
  return st;
}

torch::Tensor batch_values(policy::ActorCritic& net, const PpoBatch& b) {
  torch::NoGradGuard ng;
  const int64_t B = b.log_prob.size(0), U = b.obs_seq.size(0);
  auto values = torch::zeros({B}, torch::kFloat);
  constexpr int64_t kChunk = 256;  // units per forward pass: bounded memory for any batch
  net->eval();
  for (int64_t start = 0; start < U; start += kChunk) {
    auto idx = torch::arange(start, std::min(start + kChunk, U), torch::kLong);
    auto mb = minibatch_forward(net, b.obs_seq, b.lengths, b.first, b.count, b.offset, idx);
    values.index_put_({mb.frames}, mb.out.value);
  }
  return values;
}

double critic_epoch(policy::ActorCritic& net, torch::optim::Adam& critic_opt, const PpoBatch& b,
                    const PpoConfig& cfg, at::Generator& gen) {
  const int64_t U = b.obs_seq.size(0);
  const int64_t n_mb = std::min<int64_t>(cfg.num_minibatches(), U);
  const int64_t mb_size = (U + n_mb - 1) / n_mb;
  net->train();
  auto perm = torch::randperm(U, gen, torch::TensorOptions().dtype(torch::kLong));
  double sum = 0;
  int count = 0;
  for (int64_t start = 0; start < U; start += mb_size) {
    auto mb = minibatch_forward(net, b.obs_seq, b.lengths, b.first, b.count, b.offset,
                                perm.slice(0, start, std::min(start + mb_size, U)));
    auto v_loss = 0.5 * (mb.out.value - b.ret.index_select(0, mb.frames)).pow(2).mean();
    critic_opt.zero_grad();
    v_loss.backward();
    std::vector<torch::Tensor> params;
    for (auto& g : critic_opt.param_groups())
      for (auto& p : g.params()) params.push_back(p);
    torch::nn::utils::clip_grad_norm_(params, cfg.max_grad_norm());
    critic_opt.step();
    sum += v_loss.item<double>();
    ++count;
  }
  net->eval();
  return count ? sum / count : 0;
}

}  // namespace fishrl::ppo
