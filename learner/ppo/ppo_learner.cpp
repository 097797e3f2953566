#include "ppo_learner.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <numeric>
#include <stdexcept>

#include "bc.h"
#include "checkpoint.h"
#include "config_load.h"
#include "crc32c.h"
#include "gae.h"
#include "learner_state.h"
#include "ppo_update.h"

namespace fishrl::ppo {

struct PpoLearner::Impl {
  LearnerState s;
  // counters() and version() may be read from another thread while update() runs (PpoJob trains on a
  // worker thread): they read this snapshot, refreshed under the lock whenever the counters change.
  mutable std::mutex m;
  Counters snapshot;
  void publish() {
    std::lock_guard<std::mutex> g(m);
    snapshot = {s.iteration, s.global_step, s.version, s.has_best, s.best_metric};
  }
};

namespace {

// Observation windows of one fragment: row t's window (and, if with_next, next_obs's as row T).
struct Windows {
  std::vector<float> obs;  // [n x K x D]
  std::vector<int64_t> len;
};

void append_windows(const Trajectory& t, int K, int D, bool with_next, Windows& w) {
  const int T = int(t.obs.size()) / D;
  const int H = std::min<int>(int(t.history.size()) / D, K - 1);
  std::vector<float> rows;
  rows.reserve(size_t(H + T + 1) * D);
  rows.insert(rows.end(), t.history.end() - ptrdiff_t(H) * D, t.history.end());
  rows.insert(rows.end(), t.obs.begin(), t.obs.end());
  if (with_next) rows.insert(rows.end(), t.next_obs.begin(), t.next_obs.end());
  const int n_rows = int(rows.size()) / D;
  const int first = with_next ? H + T : H, last = with_next ? H + T : H + T - 1;
  for (int r = first; r <= last; ++r) {
    w.obs.resize(w.obs.size() + size_t(K) * D);
    w.len.push_back(0);
    policy::fill_window(rows.data(), n_rows, r, K, D, w.obs.data() + w.obs.size() - size_t(K) * D,
                        &w.len.back());
  }
}

void append_row_windows(const Trajectory& t, int K, int D, Windows& w) { append_windows(t, K, D, false, w); }

// Transformer: a fragment's frames cut into segments of at most kSegmentFrames (near-equal lengths), each a
// sequence of up to R-1 observations of context (history or earlier frames) followed by its frames; one
// pass over a sequence gives all its frames' outputs. Longer segments share more context per frame;
// shorter ones give more units to draw minibatches from.
constexpr int kSegmentFrames = 128;

struct Segments {
  std::vector<std::vector<float>> rows;  // per segment [len x D]
  std::vector<int64_t> first, count, offset;
  int64_t frames = 0;
};

void append_segments(const Trajectory& t, int R, int D, Segments& s) {
  const int T = int(t.obs.size()) / D;
  const int H = std::min<int>(int(t.history.size()) / D, R - 1);
  std::vector<float> rows;
  rows.reserve(size_t(H + T) * D);
  rows.insert(rows.end(), t.history.end() - ptrdiff_t(H) * D, t.history.end());
  rows.insert(rows.end(), t.obs.begin(), t.obs.end());
  const int n = (T + kSegmentFrames - 1) / kSegmentFrames;
  for (int k = 0, f0 = 0; k < n; ++k) {
    const int len = (T - f0) / (n - k);     // near-equal pieces
    const int p = std::min(R - 1, H + f0);  // context before the piece's first frame
    const auto from = rows.begin() + ptrdiff_t(H + f0 - p) * D,
               to = rows.begin() + ptrdiff_t(H + f0 + len) * D;
    s.rows.emplace_back(from, to);
    s.first.push_back(p), s.count.push_back(len), s.offset.push_back(s.frames);
    s.frames += len, f0 += len;
  }
}

// Right-padded [N, S, D] sequences and their lengths.
std::pair<torch::Tensor, torch::Tensor> pad_sequences(const std::vector<std::vector<float>>& seqs, int D) {
  size_t S = 1;
  for (auto& r : seqs) S = std::max(S, r.size() / size_t(D));
  auto out = torch::zeros({int64_t(seqs.size()), int64_t(S), D});
  std::vector<int64_t> len;
  float* p = out.data_ptr<float>();
  for (size_t i = 0; i < seqs.size(); ++i) {
    std::copy(seqs[i].begin(), seqs[i].end(), p + i * S * size_t(D));
    len.push_back(int64_t(seqs[i].size()) / D);
  }
  return {out, torch::tensor(len, torch::kLong)};
}
void append_next_window(const Trajectory& t, int K, int D, Windows& w) { append_windows(t, K, D, true, w); }

// The update's inputs for a batch of fragments: per-frame windows (MLP) or segments (transformer), in the
// order of the frames.
void set_inputs(const std::vector<Trajectory>& batch, const policy::ActorCritic& net, int D, PpoBatch& pb) {
  const int K = net->context();
  if (net->transformer()) {
    Segments segs;
    for (const auto& t : batch) append_segments(t, K, D, segs);
    std::tie(pb.obs_seq, pb.lengths) = pad_sequences(segs.rows, D);
    pb.first = torch::tensor(segs.first, torch::kLong);
    pb.count = torch::tensor(segs.count, torch::kLong);
    pb.offset = torch::tensor(segs.offset, torch::kLong);
    return;
  }
  Windows rows;
  for (const auto& t : batch) append_row_windows(t, K, D, rows);
  const int64_t B = int64_t(rows.len.size());
  pb.obs_seq = torch::from_blob(rows.obs.data(), {B, K, D}, torch::kFloat).clone();
  pb.lengths = torch::tensor(rows.len, torch::kLong);
}

torch::Tensor tensor_of(std::vector<float>& v, std::vector<int64_t> shape) {
  return torch::from_blob(v.data(), shape, torch::kFloat).clone();
}

void check_fragment(const Trajectory& t, int D, int A, bool need_rl, bool need_actions, size_t index) {
  const size_t T = t.obs.size() / size_t(D);  // rewards etc. are checked against it when they are needed
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument("trajectory " + std::to_string(index) + " (episode " +
                                std::to_string(t.episode_id) + ", step " + std::to_string(t.first_step) +
                                "): " + what);
  };
  if (T == 0) fail("no frames");
  if (t.obs.size() % size_t(D) != 0)
    fail("obs has " + std::to_string(t.obs.size()) + " numbers, not a multiple of obs_dim " +
         std::to_string(D));
  if (t.history.size() % size_t(D) != 0) fail("history is not a whole number of observations");
  if (need_actions && t.action.size() != T * A) fail("action has the wrong size");
  if (need_rl) {
    if (t.reward.size() != T) fail("reward has the wrong size");
    if (t.raw_action.size() != T * A) fail("raw_action has the wrong size");
    if (t.log_prob.size() != T || t.value.size() != T) fail("log_prob/value have the wrong size");
    if (!t.terminated && t.next_obs.size() != size_t(D))
      fail("next_obs is needed to bootstrap (not terminated)");
  }
}

}  // namespace

PpoLearner::PpoLearner(const LearnerOptions& o) : impl_(std::make_unique<Impl>()) {
  auto& s = impl_->s;
  if (o.obs_dim < 1 || o.act_dim < 1)
    throw std::invalid_argument("PpoLearner: obs_dim and act_dim must be >= 1");
  if (o.total_steps < 1) throw std::invalid_argument("PpoLearner: total_steps must be >= 1");
  s.policy = o.policy, s.ppo = o.ppo, s.bc = o.bc;
  s.obs_dim = o.obs_dim, s.act_dim = o.act_dim, s.low = o.low, s.high = o.high, s.total_steps = o.total_steps;
  // Over the texts with defaults filled in: a config as given and as saved in the run dir hash the same.
  const std::string cfg =
      text_with_defaults(o.policy) + "|" + text_with_defaults(o.ppo) + "|" + text_with_defaults(o.bc);
  char hex[16];
  std::snprintf(hex, sizeof hex, "%08x", crc32c(cfg));
  s.config_hash = hex;

  torch::manual_seed(o.seed);  // module initialisation draws from the global generator
  s.net = policy::ActorCritic(o.policy, o.obs_dim, o.act_dim, o.low, o.high);
  s.net->eval();
  s.opt = std::make_unique<torch::optim::Adam>(
      s.net->parameters(), torch::optim::AdamOptions(o.ppo.learning_rate()).eps(o.ppo.adam_eps()));
  s.gen = at::make_generator<at::CPUGeneratorImpl>(o.seed);
  s.obs_rms = RunningMeanStd(o.obs_dim);
  s.reward_scaler = RewardScaler(o.ppo.gamma(), o.ppo.reward_clip());
  impl_->publish();
}

PpoLearner::~PpoLearner() = default;

std::string PpoLearner::weights_blob() const { return impl_->s.net->to_blob(); }
uint64_t PpoLearner::version() const {
  std::lock_guard<std::mutex> g(impl_->m);
  return impl_->snapshot.version;
}
std::string PpoLearner::architecture() const { return impl_->s.net->architecture(); }

UpdateStats PpoLearner::update(std::vector<Trajectory>&& batch) {
  auto& s = impl_->s;
  const int K = s.net->context(), D = s.obs_dim, A = s.act_dim;
  for (size_t i = 0; i < batch.size(); ++i) check_fragment(batch[i], D, A, true, false, i);
  UpdateStats none;
  if (batch.empty()) return none;

  // The bootstrap windows (ending at next_obs).
  Windows next;
  std::vector<int> next_index(batch.size(), -1);
  std::vector<float> raw, logp, val;
  double lag_sum = 0, lag_max = 0;
  size_t B = 0;
  for (size_t i = 0; i < batch.size(); ++i) {
    const auto& t = batch[i];
    if (!t.terminated) next_index[i] = int(next.len.size()), append_next_window(t, K, D, next);
    raw.insert(raw.end(), t.raw_action.begin(), t.raw_action.end());
    logp.insert(logp.end(), t.log_prob.begin(), t.log_prob.end());
    val.insert(val.end(), t.value.begin(), t.value.end());
    const double lag = t.weights_version <= s.version ? double(s.version - t.weights_version) : 0.0;
    lag_sum += lag * double(t.size()), lag_max = std::max(lag_max, lag);
    B += t.size();
  }

  // 1. Bootstrap values with the current weights (the ones that acted, in synchronous rounds).
  auto bootstrap = [&] {
    std::vector<float> boot(next.len.size(), 0.f);
    if (!boot.empty()) {
      torch::NoGradGuard ng;
      auto out = s.net->forward(tensor_of(next.obs, {int64_t(next.len.size()), K, D}),
                                torch::tensor(next.len, torch::kLong));
      auto v = out.value.contiguous();
      std::copy(v.data_ptr<float>(), v.data_ptr<float>() + v.numel(), boot.begin());
    }
    return boot;
  };
  std::vector<float> boot = bootstrap();

  // 2. Reward scaling (once: it moves the running statistics).
  std::vector<std::vector<float>> scaled(batch.size());
  for (size_t i = 0; i < batch.size(); ++i) {
    auto& t = batch[i];
    scaled[i] = t.reward;
    if (s.ppo.norm_reward()) s.reward_scaler.scale(t.episode_id, t.first_step, t.episode_ends(), scaled[i]);
  }
  // 3. GAE per fragment, from the per-frame values `v` (frame order).
  std::vector<float> adv, ret;
  auto gae_all = [&](const std::vector<float>& v) {
    adv.clear(), ret.clear();
    size_t off = 0;
    for (size_t i = 0; i < batch.size(); ++i) {
      const size_t n = batch[i].size();
      const float bv = next_index[i] >= 0 ? boot[size_t(next_index[i])] : 0.f;
      auto g = gae_fragment(scaled[i], std::span<const float>(v.data() + off, n), bv, batch[i].terminated,
                            s.ppo.gamma(), s.ppo.gae_lambda());
      adv.insert(adv.end(), g.advantages.begin(), g.advantages.end());
      ret.insert(ret.end(), g.returns.begin(), g.returns.end());
      off += n;
    }
  };
  gae_all(val);

  PpoBatch pb;
  const int64_t b = int64_t(B);
  set_inputs(batch, s.net, D, pb);  // the windows the workers acted on (transformer: segments)
  pb.raw_action = tensor_of(raw, {b, A});
  pb.log_prob = tensor_of(logp, {b});
  pb.value = tensor_of(val, {b});
  pb.advantage = tensor_of(adv, {b});
  pb.ret = tensor_of(ret, {b});

  // The critic's warm-up (ppo.critic_warmup_epochs, the run's first update only): a policy cloned by BC
  // starts with a critic nobody trained, whose values make the first advantages noise (measured on the main
  // job: explained variance -0.77, clipfrac 0.51 at update 1). Each epoch fits the critic alone to the
  // lambda-returns of its own current values, then the update runs on the warmed values.
  double warmup_loss = -1;
  if (s.ppo.critic_warmup_epochs() > 0 && s.iteration == 0) {
    std::vector<torch::Tensor> critic_params;
    if (s.net->critic)
      for (auto& p : s.net->critic->parameters()) critic_params.push_back(p);
    for (auto& p : s.net->critic_head->parameters()) critic_params.push_back(p);
    torch::optim::Adam critic_opt(critic_params,
                                  torch::optim::AdamOptions(s.ppo.critic_warmup_lr()).eps(s.ppo.adam_eps()));
    auto to_vector = [](const torch::Tensor& t) {
      auto c = t.contiguous();
      return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
    };
    for (uint32_t e = 0; e < s.ppo.critic_warmup_epochs(); ++e) {
      boot = bootstrap();
      gae_all(to_vector(batch_values(s.net, pb)));
      pb.ret = tensor_of(ret, {b});
      warmup_loss = critic_epoch(s.net, critic_opt, pb, s.ppo, s.gen);
    }
    boot = bootstrap();
    val = to_vector(batch_values(s.net, pb));
    gae_all(val);
    pb.value = tensor_of(val, {b});
    pb.advantage = tensor_of(adv, {b});
    pb.ret = tensor_of(ret, {b});
  }

  // 4. Learning rate: linear annealing over total_steps (CleanRL: frac = 1 - (iteration - 1) /
  // num_iterations,
  //    whose last value is 1 / num_iterations; here num_iterations = total_steps / num_steps).
  double lr = s.ppo.learning_rate();
  if (s.ppo.anneal_lr()) {
    const double frac = 1.0 - double(s.global_step) / double(s.total_steps);
    const double floor =
        std::max(s.ppo.min_lr_frac(), std::min(1.0, double(s.ppo.num_steps()) / double(s.total_steps)));
    lr *= std::max(frac, floor);
  }

  // 5. The update.
  UpdateStats st = ppo_update(s.net, *s.opt, pb, s.ppo, lr, s.gen);
  st.critic_warmup_loss = warmup_loss;

  // 6. Observation normaliser takes in the new observations; the next weights carry it to the workers.
  if (s.ppo.norm_obs() && !s.ppo.freeze_obs_norm()) {
    for (const auto& t : batch) s.obs_rms.update(std::span<const float>(t.obs));
    s.net->set_obs_stats(s.obs_rms.mean, s.obs_rms.var, s.obs_rms.count);
  }

  ++s.iteration;
  s.global_step += B;
  ++s.version;
  st.trajectories = batch.size();
  st.reward_std = s.ppo.norm_reward() ? s.reward_scaler.std() : 1.0;
  st.version_lag_mean = lag_sum / double(B);
  st.version_lag_max = lag_max;
  st.iteration = s.iteration, st.global_step = s.global_step, st.weights_version = s.version;
  impl_->publish();
  return st;
}

BcStats PpoLearner::bc_fit(const std::vector<Trajectory>& reference) {
  auto& s = impl_->s;
  const int K = s.net->context(), D = s.obs_dim, A = s.act_dim;
  for (size_t i = 0; i < reference.size(); ++i) check_fragment(reference[i], D, A, false, true, i);
  if (reference.empty()) throw std::invalid_argument("bc_fit: no reference trajectories");

  if (s.ppo.norm_obs()) {
    for (const auto& t : reference) s.obs_rms.update(std::span<const float>(t.obs));
    s.net->set_obs_stats(s.obs_rms.mean, s.obs_rms.var, s.obs_rms.count);
  }

  // Held-out split by fragment (frames of one fragment are strongly correlated), seeded.
  const int64_t n = int64_t(reference.size());
  auto perm = torch::randperm(n, s.gen, torch::TensorOptions().dtype(torch::kLong));
  int64_t n_held = int64_t(double(n) * s.bc.heldout_fraction() + 0.5);
  if (s.bc.heldout_fraction() > 0 && n >= 2)
    n_held = std::clamp<int64_t>(n_held, 1, n - 1);
  else
    n_held = 0;

  auto make = [&](int64_t from, int64_t to) {
    Windows w;
    std::vector<float> target;
    for (int64_t k = from; k < to; ++k) {
      const auto& t = reference[size_t(perm[k].item<int64_t>())];
      append_row_windows(t, K, D, w);
      target.insert(target.end(), t.action.begin(), t.action.end());
    }
    BcBatch b;
    const int64_t N = int64_t(w.len.size());
    if (N == 0) return b;
    b.obs_seq = tensor_of(w.obs, {N, K, D});
    b.lengths = torch::tensor(w.len, torch::kLong);
    b.target = tensor_of(target, {N, A});
    return b;
  };
  BcBatch held = make(0, n_held), train = make(n_held, n);
  BcStats st = ppo::bc_fit(s.net, train, held, s.bc, s.gen);
  s.net->eval();
  ++s.version;
  impl_->publish();
  return st;
}

std::string PpoLearner::save_checkpoint(const std::string& dir, std::optional<double> metric,
                                        const std::map<std::string, std::string>& extras,
                                        uint32_t keep_last) {
  auto& s = impl_->s;
  const bool best = metric && (!s.has_best || *metric > s.best_metric);
  if (best) s.has_best = true, s.best_metric = *metric, impl_->publish();
  const std::string bytes = encode_checkpoint(s, extras);
  const std::string path = checkpoint_path(dir, s.iteration);
  write_file_atomic(path, bytes);
  if (best) write_file_atomic(best_checkpoint_path(dir), bytes);
  prune_checkpoints(dir, std::max<uint32_t>(1, keep_last));
  spdlog::debug("checkpoint {} ({} bytes{})", path, bytes.size(), best ? ", new best" : "");
  return path;
}

std::map<std::string, std::string> PpoLearner::load_checkpoint(const std::string& dir_or_file) {
  const std::string path = checkpoint_file(dir_or_file);
  auto extras = decode_checkpoint(impl_->s, read_file(path));
  impl_->s.net->eval();
  impl_->publish();
  spdlog::info("resumed from {}: iteration {}, global_step {}, weights version {}", path, impl_->s.iteration,
               impl_->s.global_step, impl_->s.version);
  return extras;
}

PpoLearner::Counters PpoLearner::counters() const {
  std::lock_guard<std::mutex> g(impl_->m);
  return impl_->snapshot;
}

std::vector<float> PpoLearner::log_probs(const std::vector<Trajectory>& batch) const {
  auto& s = impl_->s;
  for (size_t i = 0; i < batch.size(); ++i) check_fragment(batch[i], s.obs_dim, s.act_dim, true, false, i);
  PpoBatch pb;
  set_inputs(batch, s.net, s.obs_dim, pb);
  std::vector<float> raw;
  for (const auto& t : batch) raw.insert(raw.end(), t.raw_action.begin(), t.raw_action.end());
  torch::NoGradGuard ng;
  auto mb = minibatch_forward(s.net, pb.obs_seq, pb.lengths, pb.first, pb.count, pb.offset,
                              torch::arange(pb.obs_seq.size(0), torch::kLong));
  auto u = torch::from_blob(raw.data(), {int64_t(raw.size()) / s.act_dim, s.act_dim}, torch::kFloat);
  auto lp = s.net->log_prob(mb.out.mean, u.index_select(0, mb.frames)).contiguous();
  std::vector<float> out(size_t(lp.numel()));
  auto fr = mb.frames.contiguous();
  for (int64_t i = 0; i < lp.numel(); ++i) out[size_t(fr.data_ptr<int64_t>()[i])] = lp.data_ptr<float>()[i];
  return out;
}

void PpoLearner::evaluate(const Trajectory& t, std::vector<float>* mean_actions,
                          std::vector<float>* values) const {
  auto& s = impl_->s;
  const int K = s.net->context(), D = s.obs_dim;
  check_fragment(t, D, s.act_dim, false, false, 0);
  Windows w;
  append_row_windows(t, K, D, w);
  torch::NoGradGuard ng;
  auto out =
      s.net->forward(tensor_of(w.obs, {int64_t(w.len.size()), K, D}), torch::tensor(w.len, torch::kLong));
  if (mean_actions) {
    auto a = s.net->squash(out.mean).contiguous();
    mean_actions->assign(a.data_ptr<float>(), a.data_ptr<float>() + a.numel());
  }
  if (values) {
    auto v = out.value.contiguous();
    values->assign(v.data_ptr<float>(), v.data_ptr<float>() + v.numel());
  }
}

std::vector<float> PpoLearner::flat_state() const {
  std::vector<float> out;
  auto add = [&](const torch::Tensor& t) {
    auto c = t.detach().to(torch::kFloat).contiguous().flatten();
    out.insert(out.end(), c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  };
  for (auto& p : impl_->s.net->parameters()) add(p);
  for (auto& b : impl_->s.net->buffers()) add(b);
  return out;
}

double PpoLearner::log_std_mean() const { return impl_->s.net->log_std.mean().item<double>(); }

}  // namespace fishrl::ppo
