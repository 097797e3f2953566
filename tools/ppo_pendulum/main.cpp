// fishrl-ppo-pendulum [mlp|transformer] [total_steps] [seed] [ppo: TEXT] [policy: TEXT]: the in-process PPO
// learning curve on Pendulum-v1. TEXT is protobuf text merged into the recommended PpoConfig / PolicyConfig,
// e.g. fishrl-ppo-pendulum mlp 200000 1 'ppo: gamma: 0.95 num_minibatches: 32'.
// Prints one line per update (global step, episodes, mean return of the last 20 episodes, KL, clipfrac,
// seconds) and a final summary line; exit status 0 if the bar is met (MLP >= -250, transformer >=
// -400).
#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "pendulum_loop.h"
#include "policy_runtime.h"

int main(int argc, char** argv) {
  setenv("OPENBLAS_NUM_THREADS", "1", 0);
  fishrl::policy::set_torch_threads(1);
  const std::string arch = argc > 1 ? argv[1] : "mlp";
  if (arch != "mlp" && arch != "transformer") {
    std::fprintf(stderr, "usage: fishrl-ppo-pendulum [mlp|transformer] [total_steps] [seed]\n");
    return 2;
  }
  auto opt = fishrl::ppo_pendulum::recommended(arch == "mlp" ? fishrl::PolicyConfig::MLP
                                                             : fishrl::PolicyConfig::TRANSFORMER);
  if (argc > 2) opt.total_steps = std::strtoull(argv[2], nullptr, 10);
  if (argc > 3) opt.seed = std::strtoull(argv[3], nullptr, 10);
  for (int i = 4; i < argc; ++i) {
    const std::string a = argv[i];
    bool ok = false;
    if (a.rfind("ppo:", 0) == 0) ok = google::protobuf::TextFormat::MergeFromString(a.substr(4), &opt.ppo);
    if (a.rfind("policy:", 0) == 0)
      ok = google::protobuf::TextFormat::MergeFromString(a.substr(7), &opt.policy);
    if (!ok) {
      std::fprintf(stderr, "cannot use argument '%s' (expected 'ppo: FIELDS' or 'policy: FIELDS')\n",
                   a.c_str());
      return 2;
    }
  }
  std::printf("# ppo { %s }\n# policy { %s }\n", opt.ppo.ShortDebugString().c_str(),
              opt.policy.ShortDebugString().c_str());
  std::printf(
      "# arch=%s total_steps=%llu seed=%llu\n# step episodes mean_return_last20 approx_kl clipfrac "
      "explained_variance action_std seconds\n",
      arch.c_str(), static_cast<unsigned long long>(opt.total_steps),
      static_cast<unsigned long long>(opt.seed));
  auto res = fishrl::ppo_pendulum::run(opt, [](const fishrl::ppo_pendulum::Iteration& it) {
    std::printf("%8llu %6llu %10.2f %8.5f %6.3f %7.3f %6.3f %7.1f\n",
                static_cast<unsigned long long>(it.global_step), static_cast<unsigned long long>(it.episodes),
                it.mean_return_last20, it.stats.approx_kl, it.stats.clipfrac, it.stats.explained_variance,
                it.stats.action_std_mean, it.seconds);
    std::fflush(stdout);
  });
  const double bar = arch == "mlp" ? -250.0 : -400.0;
  std::printf("# final mean_return_last20=%.2f (bar %.0f) episodes=%zu seconds=%.1f\n",
              res.mean_return_last20, bar, res.episode_returns.size(), res.seconds);
  return res.mean_return_last20 >= bar ? 0 : 1;
}
