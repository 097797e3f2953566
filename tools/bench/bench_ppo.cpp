// fishrl-bench ppo [frames=10000] [repeats=1] [obs=20] [act=4]: PPO update time per 10,000 frames and
// PolicyRuntime forward time per step, transformer (K=16, d_model 64, 4 heads, 2 layers, ff 128) and MLP
// (2x64), on the fish's dimensions (20 observations, 4 actions in +-0.03) with CleanRL's update (10 epochs,
// 32 minibatches); plus the process's peak RSS so far (the transformer runs first). One LibTorch/OpenBLAS
// thread. "update s" is wall time, "cpu-s" the process CPU time (the machine may be shared).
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

fishrl::PolicyConfig policy(bool transformer, bool shared) {
  fishrl::PolicyConfig p;
  p.set_shared_trunk(shared);
  p.set_arch(transformer ? fishrl::PolicyConfig::TRANSFORMER : fishrl::PolicyConfig::MLP);
  p.set_history(16);
  p.set_d_model(64);
  p.set_heads(4);
  p.set_layers(2);
  p.set_feedforward(128);
  p.set_hidden(64);
  p.set_mlp_layers(2);
  return p;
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

FISHRL_BENCH(
    ppo, "PPO update s per 10k frames, PolicyRuntime us per step (transformer K=16 w=64, MLP), peak RSS") {
  // args: frames=N repeats=N obs=N act=N
  fishrl::policy::set_torch_threads(1);
  const int frames = std::stoi(arg(args, "frames", "10000"));
  const int repeats = std::stoi(arg(args, "repeats", "1"));
  const int D = std::stoi(arg(args, "obs", "20")), A = std::stoi(arg(args, "act", "4"));
  const std::vector<float> low(size_t(A), -0.03f), high(size_t(A), 0.03f);
  std::printf(
      "fishrl-bench ppo: obs %d, act %d, %d frames per update, 10 epochs x 32 minibatches, 1 thread\n", D, A,
      frames);
  std::printf("%-20s %10s %13s %13s %15s %15s %12s\n", "policy", "params+buf", "update s/10k", "update cpu-s",
              "act us/step med", "act us/step p95", "peak RSS MB");
  struct Case {
    const char* name;
    bool transformer, shared;
  };
  for (Case c : {Case{"transformer", true, false}, Case{"transformer-shared", true, true},
                 Case{"mlp", false, false}}) {
    const bool transformer = c.transformer;
    fishrl::ppo::LearnerOptions o;
    o.policy = policy(transformer, c.shared);
    o.obs_dim = D, o.act_dim = A, o.low = low, o.high = high, o.total_steps = uint64_t(frames) * 100;
    fishrl::ppo::PpoLearner learner(o);
    std::mt19937 rng(1);
    double best = 1e300, best_cpu = 1e300;
    for (int r = 0; r < repeats; ++r) {
      auto batch = synthetic(frames, D, A, rng);
      const auto t0 = Clock::now();
      const double c0 = cpu_s();
      learner.update(std::move(batch));
      best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
      best_cpu = std::min(best_cpu, cpu_s() - c0);
    }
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
    const size_t params = learner.flat_state().size();
    std::printf("%-20s %10zu %13.3f %13.3f %15.1f %15.1f %12.1f\n", c.name, params, best * 10000.0 / frames,
                best_cpu * 10000.0 / frames, us[us.size() / 2], us[us.size() * 95 / 100], peak_rss_mb());
    std::fflush(stdout);
  }
  return 0;
}
