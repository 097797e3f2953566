#include "bc.h"

#include <spdlog/spdlog.h>

namespace fishrl::ppo {

torch::Tensor bc_loss(policy::ActorCritic& net, const torch::Tensor& obs_seq, const torch::Tensor& lengths,
                      const torch::Tensor& target) {
  auto out = net->forward(obs_seq, lengths);
  return (net->squash(out.mean) - target).pow(2).mean();
}

namespace {

double eval_loss(policy::ActorCritic& net, const BcBatch& b) {
  torch::NoGradGuard ng;
  const int64_t N = b.obs_seq.size(0), chunk = 4096;
  double sum = 0;
  for (int64_t s = 0; s < N; s += chunk) {
    const int64_t e = std::min(N, s + chunk);
    sum += bc_loss(net, b.obs_seq.slice(0, s, e), b.lengths.slice(0, s, e), b.target.slice(0, s, e))
               .item<double>() *
           double(e - s);
  }
  return sum / double(N);
}

}  // namespace

BcStats bc_fit(policy::ActorCritic& net, const BcBatch& train, const BcBatch& heldout, const BcConfig& cfg,
               at::Generator& gen) {
  BcStats st;
  const int64_t N = train.obs_seq.size(0);
  st.train_frames = uint64_t(N);
  st.heldout_frames = heldout.obs_seq.defined() ? uint64_t(heldout.obs_seq.size(0)) : 0;
  if (N == 0) throw std::invalid_argument("bc_fit: no training frames");

  // Only the actor is fitted (its trunk, head); the critic and log-std are left alone.
  std::vector<torch::Tensor> params;
  for (auto& p : net->actor->parameters()) params.push_back(p);
  for (auto& p : net->actor_head->parameters()) params.push_back(p);
  torch::optim::Adam opt(params, torch::optim::AdamOptions(cfg.learning_rate()));

  auto record = [&] {
    st.train_loss.push_back(eval_loss(net, train));
    if (st.heldout_frames) st.heldout_loss.push_back(eval_loss(net, heldout));
  };
  record();
  const int64_t mb = std::min<int64_t>(cfg.minibatch_size(), N);
  for (uint32_t epoch = 0; epoch < cfg.epochs(); ++epoch) {
    auto perm = torch::randperm(N, gen, torch::TensorOptions().dtype(torch::kLong));
    for (int64_t s = 0; s < N; s += mb) {
      auto idx = perm.slice(0, s, std::min(N, s + mb));
      auto loss = bc_loss(net, train.obs_seq.index_select(0, idx), train.lengths.index_select(0, idx),
                          train.target.index_select(0, idx));
      opt.zero_grad();
      loss.backward();
      opt.step();
    }
    record();
    spdlog::debug("bc epoch {}: train {:.6g} heldout {:.6g}", epoch + 1, st.train_loss.back(),
                  st.heldout_loss.empty() ? 0.0 : st.heldout_loss.back());
  }
  net->set_log_std(cfg.log_std_after());
  st.log_std_after = cfg.log_std_after();
  return st;
}

}  // namespace fishrl::ppo
