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

BandedLayerImpl::BandedLayerImpl(int d, int heads, int feedforward, int band) : heads_(heads), band_(band) {
  qkv = register_module("qkv", torch::nn::Linear(d, 3 * d));
  out = register_module("out", torch::nn::Linear(d, d));
  ff1 = register_module("ff1", torch::nn::Linear(d, feedforward));
  ff2 = register_module("ff2", torch::nn::Linear(feedforward, d));
  ln1 = register_module("ln1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({int64_t(d)})));
  ln2 = register_module("ln2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({int64_t(d)})));
  // ALiBi's slopes (2^(-8 h / H)) as the initial bias, so each head starts with its own recency preference.
  auto slopes = torch::pow(2.0, -8.0 * torch::arange(1, heads + 1, torch::kFloat) / double(heads));
  rel_bias = register_parameter("rel_bias", -slopes.unsqueeze(1) * torch::arange(band, torch::kFloat));
  torch::NoGradGuard g;
  torch::nn::init::xavier_uniform_(qkv->weight);  // as LibTorch's MultiheadAttention
  torch::nn::init::constant_(qkv->bias, 0.0);
  torch::nn::init::constant_(out->bias, 0.0);
}

torch::Tensor BandedLayerImpl::forward(const torch::Tensor& x, const torch::Tensor& past_k,
                                       const torch::Tensor& past_v, torch::Tensor* k_all,
                                       torch::Tensor* v_all) {
  const int64_t N = x.size(0), T = x.size(1), d = x.size(2), dh = d / heads_;
  auto qkv_ = qkv->forward(x).view({N, T, 3, heads_, dh}).permute({2, 0, 3, 1, 4});  // [3, N, H, T, dh]
  auto q = qkv_[0], k = qkv_[1], v = qkv_[2];
  if (past_k.defined() && past_k.size(2) > 0) k = torch::cat({past_k, k}, 2), v = torch::cat({past_v, v}, 2);
  const int64_t C = k.size(2) - T;
  // offset of key j from query i = (C + i) - j; inside the band 0..K-1 it indexes rel_bias, else -inf.
  auto offset = (torch::arange(T, torch::kLong).unsqueeze(1) + C) - torch::arange(C + T, torch::kLong);
  auto in_band = (offset >= 0) & (offset < band_);
  auto table = torch::cat({rel_bias, torch::full({heads_, 1}, -std::numeric_limits<float>::infinity())}, 1);
  auto bias =
      table.index_select(1, torch::where(in_band, offset, int64_t(band_)).flatten()).view({heads_, T, C + T});
  auto att = torch::softmax(torch::matmul(q, k.transpose(2, 3)) / std::sqrt(double(dh)) + bias, -1);
  auto o = torch::matmul(att, v).transpose(1, 2).reshape({N, T, d});
  if (k_all) *k_all = k;
  if (v_all) *v_all = v;
  auto h = ln1->forward(x + out->forward(o));
  return ln2->forward(h + ff2->forward(torch::relu(ff1->forward(h))));
}

TrunkImpl::TrunkImpl(const PolicyConfig& cfg, int obs_dim)
    : transformer_(cfg.arch() == PolicyConfig::TRANSFORMER), band_(context_length(cfg)) {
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
  for (uint32_t l = 0; l < cfg.layers(); ++l)
    layers_.push_back(register_module("layer" + std::to_string(l),
                                      BandedLayer(d, int(cfg.heads()), int(cfg.feedforward()), band_)));
  features_ = d;
}

// Runs the layers over new tokens h [N, T, d] after the cached ones (`in`, may be null); with `out`, each
// layer's keys/values of the last K-1 tokens are stored there (out may equal in).
torch::Tensor TrunkImpl::run(torch::Tensor h, KvCache* in, KvCache* out) {
  const bool cached = in && !in->empty();
  KvCache next;
  for (size_t l = 0; l < layers_.size(); ++l) {
    torch::Tensor k, v;
    h = layers_[l]->forward(h, cached ? in->k[l] : torch::Tensor(), cached ? in->v[l] : torch::Tensor(),
                            out ? &k : nullptr, out ? &v : nullptr);
    if (out) {
      const int64_t keep = std::min<int64_t>(band_ - 1, k.size(2));
      next.k.push_back(k.narrow(2, k.size(2) - keep, keep).contiguous());
      next.v.push_back(v.narrow(2, v.size(2) - keep, keep).contiguous());
    }
  }
  if (out) *out = std::move(next);
  return h;
}

torch::Tensor TrunkImpl::forward_sequence(const torch::Tensor& x_n, KvCache* cache) {
  if (!transformer_) throw std::logic_error("forward_sequence: MLP trunk");
  return run(embed_->forward(x_n), nullptr, cache);
}

torch::Tensor TrunkImpl::step(const torch::Tensor& x_n, KvCache& cache) {
  if (!transformer_) throw std::logic_error("step: MLP trunk");
  return run(embed_->forward(x_n), &cache, &cache).select(1, 0);
}

torch::Tensor TrunkImpl::forward(const torch::Tensor& x_n, const torch::Tensor& lengths) {
  const auto N = x_n.size(0);
  auto rows = torch::arange(N, torch::kLong);
  if (!transformer_) return mlp_->forward(x_n.index({rows, lengths - 1}));  // current observation only
  return forward_sequence(x_n).index({rows, lengths - 1});
}

ActorCriticImpl::ActorCriticImpl(const PolicyConfig& cfg, int obs_dim, int act_dim, std::vector<float> low,
                                 std::vector<float> high)
    : obs_dim_(obs_dim),
      act_dim_(act_dim),
      context_(receptive_field(cfg)),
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
  if (obs_seq.dim() != 3 || obs_seq.size(2) != obs_dim_ || (!transformer() && obs_seq.size(1) != 1))
    throw std::invalid_argument("policy forward: obs_seq must be [N, " +
                                std::string(transformer() ? "S" : "1") + ", " + std::to_string(obs_dim_) +
                                "]");
  auto x = normalize(obs_seq, lengths);
  auto fa = actor->forward(x, lengths);
  auto fc = critic ? critic->forward(x, lengths) : fa;
  return {actor_head->forward(fa), critic_head->forward(fc).squeeze(1)};
}

PolicyOut ActorCriticImpl::forward_sequence(const torch::Tensor& obs_seq, const torch::Tensor& lengths) {
  if (obs_seq.dim() != 3 || obs_seq.size(2) != obs_dim_)
    throw std::invalid_argument("policy forward_sequence: obs_seq must be [N, S, " +
                                std::to_string(obs_dim_) + "]");
  auto x = normalize(obs_seq, lengths);
  auto fa = actor->forward_sequence(x);
  auto fc = critic ? critic->forward_sequence(x) : fa;
  return {actor_head->forward(fa), critic_head->forward(fc).squeeze(2)};
}

PolicyOut ActorCriticImpl::step(const torch::Tensor& obs, KvCache& actor_cache, KvCache& critic_cache) {
  auto x = normalize(obs.view({1, 1, obs_dim_}), torch::ones({1}, torch::kLong));
  auto fa = actor->step(x, actor_cache);
  auto fc = critic ? critic->step(x, critic_cache) : fa;
  return {actor_head->forward(fa), critic_head->forward(fc).squeeze(1)};
}

void ActorCriticImpl::prime(const torch::Tensor& obs_seq, KvCache& actor_cache, KvCache& critic_cache) {
  auto x = normalize(obs_seq, torch::full({1}, obs_seq.size(1), torch::kLong));
  actor->forward_sequence(x, &actor_cache);
  if (critic) critic->forward_sequence(x, &critic_cache);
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
