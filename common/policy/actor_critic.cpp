#include "actor_critic.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "weights_blob.h"

namespace fishrl::policy {
namespace {

void orthogonal_init(torch::nn::Linear& l, double gain) {
  torch::NoGradGuard g;
  torch::nn::init::orthogonal_(l->weight, gain);
  torch::nn::init::constant_(l->bias, 0.0);
}

}  // namespace

TrunkImpl::TrunkImpl(const PolicyConfig& cfg, int obs_dim)
    : transformer_(cfg.arch() == PolicyConfig::TRANSFORMER), context_(context_length(cfg)) {
  if (!transformer_) {
    mlp_ = torch::nn::Sequential();
    int in = obs_dim;
    for (uint32_t i = 0; i < cfg.mlp_layers(); ++i) {
      torch::nn::Linear l(in, int(cfg.hidden()));
      orthogonal_init(l, std::sqrt(2.0));
      mlp_->push_back(l);
      mlp_->push_back(torch::nn::Tanh());
      in = int(cfg.hidden());
    }
    features_ = in;
    register_module("mlp", mlp_);
    return;
  }
  const int d = int(cfg.d_model());
  if (d % int(cfg.heads()) != 0)
    throw std::invalid_argument("policy.d_model (" + std::to_string(d) +
                                ") must be a multiple of policy.heads (" + std::to_string(cfg.heads()) + ")");
  embed_ = register_module("embed", torch::nn::Linear(obs_dim, d));
  age_ = register_module("age", torch::nn::Embedding(context_, d));
  {
    torch::NoGradGuard g;
    age_->weight.normal_(0.0, 0.02);
  }
  auto layer = torch::nn::TransformerEncoderLayerOptions(d, int(cfg.heads()))
                   .dim_feedforward(int(cfg.feedforward()))
                   .dropout(0.0);  // dropout must be 0: worker and learner log-probs have to agree
  encoder_ = register_module("encoder", torch::nn::TransformerEncoder(
                                            torch::nn::TransformerEncoderOptions(layer, int(cfg.layers()))));
  causal_ = torch::full({context_, context_}, -std::numeric_limits<float>::infinity()).triu(1);
  features_ = d;
}

torch::Tensor TrunkImpl::encode_all(const torch::Tensor& x_n, const torch::Tensor& lengths) {
  const auto N = x_n.size(0), K = x_n.size(1);
  if (K != context_)
    throw std::invalid_argument("transformer trunk: window length differs from policy.history");
  // age of position i = len - 1 - i (0 = current); padded positions get age 0 (they are never looked at).
  auto pos = torch::arange(K, torch::kLong).unsqueeze(0).expand({N, K});
  auto age = (lengths.unsqueeze(1) - 1 - pos).clamp_min(0);
  auto h = embed_->forward(x_n) + age_->forward(age);        // [N, K, d]
  auto out = encoder_->forward(h.transpose(0, 1), causal_);  // [K, N, d] (LibTorch 1.13: no batch_first)
  return out.transpose(0, 1);                                // [N, K, d]
}

torch::Tensor TrunkImpl::forward(const torch::Tensor& x_n, const torch::Tensor& lengths) {
  const auto N = x_n.size(0);
  auto rows = torch::arange(N, torch::kLong);
  if (!transformer_) return mlp_->forward(x_n.index({rows, lengths - 1}));  // current observation only
  return encode_all(x_n, lengths).index({rows, lengths - 1});
}

ActorCriticImpl::ActorCriticImpl(const PolicyConfig& cfg, int obs_dim, int act_dim, std::vector<float> low,
                                 std::vector<float> high)
    : obs_dim_(obs_dim),
      act_dim_(act_dim),
      context_(context_length(cfg)),
      tanh_(cfg.squash() == PolicyConfig::TANH),
      obs_clip_(cfg.obs_clip()),
      obs_std_min_(cfg.obs_std_min()),
      architecture_(architecture_string(cfg, obs_dim, act_dim, low, high)) {
  if (obs_dim < 1 || act_dim < 1) throw std::invalid_argument("policy: obs_dim and act_dim must be >= 1");
  if (int(low.size()) != act_dim || int(high.size()) != act_dim)
    throw std::invalid_argument("policy: action box has " + std::to_string(low.size()) + "/" +
                                std::to_string(high.size()) + " bounds for act_dim " +
                                std::to_string(act_dim));
  for (int i = 0; i < act_dim; ++i)
    if (!(high[i] > low[i]))
      throw std::invalid_argument("policy: action box needs high > low in every dimension");
  auto lo = torch::tensor(low), hi = torch::tensor(high);
  mid_ = (hi + lo) / 2;
  half_ = (hi - lo) / 2;
  log_half_sum_ = half_.log().sum();

  actor = register_module("actor", Trunk(cfg, obs_dim));
  if (!cfg.shared_trunk()) critic = register_module("critic", Trunk(cfg, obs_dim));
  actor_head = register_module("actor_head", torch::nn::Linear(actor->features(), act_dim));
  critic_head = register_module("critic_head", torch::nn::Linear(actor->features(), 1));
  orthogonal_init(actor_head, 0.01);
  orthogonal_init(critic_head, 1.0);
  log_std = register_parameter("log_std", torch::full({act_dim}, cfg.init_log_std()));
  obs_mean = register_buffer("obs_mean", torch::zeros({obs_dim}));
  obs_var = register_buffer("obs_var", torch::ones({obs_dim}));
  obs_count = register_buffer("obs_count", torch::zeros({1}, torch::kDouble));
}

torch::Tensor ActorCriticImpl::normalize(const torch::Tensor& obs_seq, const torch::Tensor& lengths) const {
  auto x = ((obs_seq - obs_mean) / (obs_var + 1e-8).sqrt()).clamp(-obs_clip_, obs_clip_);
  auto valid = torch::arange(obs_seq.size(1), torch::kLong).unsqueeze(0) < lengths.unsqueeze(1);  // [N, K]
  return x * valid.unsqueeze(2).to(x.scalar_type());
}

PolicyOut ActorCriticImpl::forward(const torch::Tensor& obs_seq, const torch::Tensor& lengths) {
  if (obs_seq.dim() != 3 || obs_seq.size(1) != context_ || obs_seq.size(2) != obs_dim_)
    throw std::invalid_argument("policy forward: obs_seq must be [N, " + std::to_string(context_) + ", " +
                                std::to_string(obs_dim_) + "]");
  auto x = normalize(obs_seq, lengths);
  auto fa = actor->forward(x, lengths);
  auto fc = critic ? critic->forward(x, lengths) : fa;
  return {actor_head->forward(fa), critic_head->forward(fc).squeeze(1)};
}

torch::Tensor ActorCriticImpl::log_prob(const torch::Tensor& mean, const torch::Tensor& raw) const {
  const double half_log_2pi = 0.5 * std::log(2.0 * M_PI);
  auto z = (raw - mean) / log_std.exp();
  auto lp = (-0.5 * z * z - log_std - half_log_2pi).sum(1);
  if (tanh_) {
    // log |da/du| = log half + log(1 - tanh(u)^2) = log half + 2 (log 2 - u - softplus(-2u))
    auto log_jac = (2.0 * (std::log(2.0) - raw - torch::nn::functional::softplus(-2.0 * raw))).sum(1);
    lp = lp - log_jac - log_half_sum_;
  }
  return lp;
}

torch::Tensor ActorCriticImpl::entropy(const torch::Tensor& mean) const {
  const double c = 0.5 + 0.5 * std::log(2.0 * M_PI);
  return (log_std + c).sum().expand({mean.size(0)});
}

torch::Tensor ActorCriticImpl::squash(const torch::Tensor& u) const {
  return mid_ + half_ * (tanh_ ? u.tanh() : u.clamp(-1.0, 1.0));
}

void ActorCriticImpl::set_obs_stats(const std::vector<double>& mean, const std::vector<double>& var,
                                    double count) {
  if (int(mean.size()) != obs_dim_ || int(var.size()) != obs_dim_)
    throw std::invalid_argument("set_obs_stats: dimension mismatch");
  torch::NoGradGuard g;
  obs_mean.copy_(torch::tensor(mean, torch::kDouble).to(torch::kFloat));
  // The floor lives in the shipped buffers, so learner and workers normalise alike.
  std::vector<double> v(var);
  for (double& x : v) x = std::max(x, obs_std_min_ * obs_std_min_);
  obs_var.copy_(torch::tensor(v, torch::kDouble).to(torch::kFloat));
  obs_count.fill_(count);
}

void ActorCriticImpl::set_log_std(double value) {
  torch::NoGradGuard g;
  log_std.fill_(value);
}

std::string ActorCriticImpl::to_blob() {
  std::ostringstream os;
  torch::serialize::OutputArchive ar;
  save(ar);
  ar.save_to(os);
  return frame_payload("FRW1", architecture_hash(architecture_), os.str());
}

void ActorCriticImpl::load_blob(const std::string& blob) {
  std::string_view payload = unframe_payload("FRW1", architecture_hash(architecture_), blob);
  torch::serialize::InputArchive ar;
  try {
    ar.load_from(payload.data(), payload.size());
    load(ar);
  } catch (const c10::Error& e) {
    throw std::runtime_error(std::string("weights blob does not load into this policy: ") +
                             e.what_without_backtrace());
  }
}

void fill_window(const float* rows, int n_rows, int end_row, int K, int D, float* out_window,
                 int64_t* out_len) {
  if (end_row < 0 || end_row >= n_rows) throw std::out_of_range("fill_window: end_row out of range");
  const int len = std::min(K, end_row + 1);
  std::memcpy(out_window, rows + size_t(end_row - len + 1) * D, sizeof(float) * size_t(len) * D);
  std::memset(out_window + size_t(len) * D, 0, sizeof(float) * size_t(K - len) * D);
  *out_len = len;
}

}  // namespace fishrl::policy
