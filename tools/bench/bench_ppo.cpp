// fishrl-bench ppo [frames=10000] [repeats=1] [obs=20] [act=4] [baseline=1]: PPO update time per 10,000
// frames (CleanRL's update: 10 epochs, 32 minibatches) and PolicyRuntime time per acting step, on the fish's
// dimensions (20 observations, 4 actions in +-0.03), for
//   * the MLP (2x64),
//   * fishrl's banded transformer (d_model 64, 4 heads, 2 layers, ff 128, separate actor and critic trunks) at
//     K = 16 and the paper's K = 20, on 1 and 2 threads,
//   * a plain LibTorch baseline in the same process: torch::nn::TransformerEncoder (same sizes, learned age
//     embedding) over every frame's own [K, D] window, as fishrl did before the banded transformer, with the
//     same epochs, minibatches, loss terms and Adam.
// "update s/10k" is wall time, "cpu-s" process CPU time (the machine may be shared); "us/frame" is wall time
// per frame and epoch; "x mlp" and "x base" divide by the MLP's and by the baseline's us/frame.
#include <torch/torch.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>

#include "bench.h"
#include "policy_runtime.h"
#include "ppo_learner.h"

namespace {
using fishrl::bench::arg;

using Clock = std::chrono::steady_clock;

double cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

fishrl::PolicyConfig policy(bool transformer, int K) {
  fishrl::PolicyConfig p;
  p.set_arch(transformer ? fishrl::PolicyConfig::TRANSFORMER : fishrl::PolicyConfig::MLP);
  p.set_history(uint32_t(K));
  p.set_d_model(64);
  p.set_heads(4);
  p.set_layers(2);
  p.set_feedforward(128);
  p.set_hidden(64);
  p.set_mlp_layers(2);
  return p;
}

// The baseline: LibTorch's own encoder over per-frame windows, actor and critic trunks, CleanRL's update
// shape. Windows are random (the cost does not depend on the values); lengths are full.
struct BaselineTrunk : torch::nn::Module {
  torch::nn::Linear embed{nullptr};
  torch::nn::Embedding age{nullptr};
  torch::nn::TransformerEncoder enc{nullptr};
  BaselineTrunk(int D, int K, int d, int heads, int layers, int ff) {
    embed = register_module("embed", torch::nn::Linear(D, d));
    age = register_module("age", torch::nn::Embedding(K, d));
    auto layer = torch::nn::TransformerEncoderLayerOptions(d, heads).dim_feedforward(ff).dropout(0.0);
    enc = register_module("enc", torch::nn::TransformerEncoder(torch::nn::TransformerEncoderOptions(layer, layers)));
  }
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& causal) {  // [N, K, D] -> [N, d]
    const int64_t K = x.size(1);
    auto h = embed->forward(x) + age->forward(torch::arange(K - 1, -1, -1, torch::kLong));
    return enc->forward(h.transpose(0, 1), causal).select(0, K - 1);
  }
};

double baseline_update_s(int frames, int K, int D, int A, int epochs, int minibatches) {
  torch::manual_seed(1);
  auto actor = std::make_shared<BaselineTrunk>(D, K, 64, 4, 2, 128);
  auto critic = std::make_shared<BaselineTrunk>(D, K, 64, 4, 2, 128);
  torch::nn::Linear mu(64, A), v(64, 1);
  std::vector<torch::Tensor> params;
  for (auto* m : std::initializer_list<torch::nn::Module*>{actor.get(), critic.get(), mu.get(), v.get()})
    for (auto& p : m->parameters()) params.push_back(p);
  torch::optim::Adam opt(params, torch::optim::AdamOptions(3e-4).eps(1e-5));
  auto causal = torch::full({K, K}, -std::numeric_limits<float>::infinity()).triu(1);
  auto x = torch::randn({frames, K, D}), raw = torch::randn({frames, A}), ret = torch::randn({frames});
  const int64_t mb = (frames + minibatches - 1) / minibatches;
  const auto t0 = Clock::now();
  for (int e = 0; e < epochs; ++e) {
    auto perm = torch::randperm(frames, torch::kLong);
    for (int64_t s = 0; s < frames; s += mb) {
      auto idx = perm.slice(0, s, std::min<int64_t>(s + mb, frames));
      auto xb = x.index_select(0, idx);
      auto m = mu->forward(actor->forward(xb, causal));
      auto val = v->forward(critic->forward(xb, causal)).squeeze(1);
      auto loss = (m - raw.index_select(0, idx)).pow(2).sum(1).mean() + 0.5 * (val - ret.index_select(0, idx)).pow(2).mean();
      opt.zero_grad();
      loss.backward();
      torch::nn::utils::clip_grad_norm_(params, 0.5);
      opt.step();
    }
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::vector<fishrl::ppo::Trajectory> synthetic(int frames, int D, int A, std::mt19937& rng) {
  std::normal_distribution<float> n(0, 1);
  std::vector<fishrl::ppo::Trajectory> out;
  uint64_t ep = 0;
  for (int left = frames; left > 0; ++ep) {
    const int T = std::min(left, 200);
    fishrl::ppo::Trajectory t;
    t.episode_id = ep;
    for (int i = 0; i < T * D; ++i) t.obs.push_back(n(rng));
    for (int i = 0; i < T * A; ++i) t.raw_action.push_back(n(rng));
    for (int i = 0; i < T; ++i)
      t.log_prob.push_back(-4 + 0.1f * n(rng)), t.value.push_back(n(rng)), t.reward.push_back(n(rng));
    t.truncated = true;
    for (int i = 0; i < D; ++i) t.next_obs.push_back(n(rng));
    out.push_back(std::move(t));
    left -= T;
  }
  return out;
}

}  // namespace

FISHRL_BENCH(ppo,
             "PPO update s per 10k frames and per frame (MLP, banded transformer K 16/20 on 1-2 threads, plain "
             "LibTorch per-window baseline), PolicyRuntime us per step, peak RSS") {
  // args: frames=N repeats=N obs=N act=N baseline=0|1
  const int frames = std::stoi(arg(args, "frames", "10000"));
  const int repeats = std::stoi(arg(args, "repeats", "1"));
  const int D = std::stoi(arg(args, "obs", "20")), A = std::stoi(arg(args, "act", "4"));
  const bool with_baseline = arg(args, "baseline", "1") != "0";
  const int epochs = 10, minibatches = 32;
  const std::vector<float> low(size_t(A), -0.03f), high(size_t(A), 0.03f);
  std::printf("fishrl-bench ppo: obs %d, act %d, %d frames per update, %d epochs x %d minibatches\n", D, A, frames,
              epochs, minibatches);
  struct Case {
    const char* name;
    bool transformer;
    int K, threads;
    bool baseline;
  };
  struct Row {
    Case c;
    size_t params = 0;
    double wall = 0, cpu = 0, act_med = 0, act_p95 = 0, rss = 0;
  };
  std::vector<Case> cases = {{"mlp", false, 1, 1, false},
                             {"banded K16", true, 16, 1, false},
                             {"banded K20 (paper)", true, 20, 1, false},
                             {"banded K20 (paper)", true, 20, 2, false}};
  if (with_baseline) cases.push_back({"libtorch windows K20", true, 20, 1, true});
  std::vector<Row> rows;
  for (const Case& c : cases) {
    fishrl::policy::set_torch_threads(c.threads);
    Row row{c};
    row.wall = row.cpu = 1e300;
    if (c.baseline) {
      const double c0 = cpu_s();
      row.wall = baseline_update_s(frames, c.K, D, A, epochs, minibatches);
      row.cpu = cpu_s() - c0;
    } else {
      fishrl::ppo::LearnerOptions o;
      o.policy = policy(c.transformer, c.K);
      o.ppo.set_update_epochs(uint32_t(epochs));
      o.ppo.set_num_minibatches(uint32_t(minibatches));
      o.obs_dim = D, o.act_dim = A, o.low = low, o.high = high, o.total_steps = uint64_t(frames) * 100;
      fishrl::ppo::PpoLearner learner(o);
      std::mt19937 rng(1);
      for (int r = 0; r < repeats; ++r) {
        auto batch = synthetic(frames, D, A, rng);
        const auto t0 = Clock::now();
        const double c0 = cpu_s();
        learner.update(std::move(batch));
        row.wall = std::min(row.wall, std::chrono::duration<double>(Clock::now() - t0).count());
        row.cpu = std::min(row.cpu, cpu_s() - c0);
      }
      fishrl::policy::set_torch_threads(1);  // workers act on one thread
      auto rt = fishrl::policy::PolicyRuntime::from_blob(o.policy, D, A, low, high, learner.weights_blob());
      rt->reset_episode(1);
      std::normal_distribution<float> n(0, 1);
      std::vector<float> obs(static_cast<size_t>(D));
      std::vector<double> us;
      for (int i = 0; i < 2200; ++i) {
        for (auto& x : obs) x = n(rng);
        const auto t0 = Clock::now();
        auto a = rt->act(obs, false);
        const double dt = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
        if (i >= 200) us.push_back(dt);  // after warm-up and once the history is full
      }
      std::sort(us.begin(), us.end());
      row.act_med = us[us.size() / 2], row.act_p95 = us[us.size() * 95 / 100];
      row.params = learner.flat_state().size();
    }
    row.rss = peak_rss_mb();
    std::printf("  %s, %d thread(s): %.3f s\n", c.name, c.threads, row.wall);
    std::fflush(stdout);
    rows.push_back(row);
  }
  auto us_per_frame = [&](const Row& r) { return r.wall * 1e6 / (double(frames) * epochs); };
  double mlp_us = 0, base_us = 0;
  for (const auto& r : rows) {
    if (!r.c.transformer) mlp_us = us_per_frame(r);
    if (r.c.baseline) base_us = us_per_frame(r);
  }
  std::printf("%-22s %3s %10s %12s %12s %9s %7s %7s %11s %11s %8s\n", "policy", "thr", "params+buf",
              "update s/10k", "update cpu-s", "us/frame", "x mlp", "base/x", "act us med", "act us p95", "RSS MB");
  for (const auto& r : rows) {
    const double u = us_per_frame(r);
    std::printf("%-22s %3d %10zu %12.3f %12.3f %9.2f %7.2f %7.2f %11.1f %11.1f %8.1f\n", r.c.name, r.c.threads,
                r.params, r.wall * 10000.0 / frames, r.cpu * 10000.0 / frames, u, u / mlp_us,
                base_us > 0 ? base_us / u : 0.0, r.act_med, r.act_p95, r.rss);
  }
  std::printf("(us/frame: wall time per frame and epoch; x mlp: that over the MLP's; base/x: the LibTorch "
              "baseline's over this one, i.e. how many times cheaper)\n");
  return 0;
}
