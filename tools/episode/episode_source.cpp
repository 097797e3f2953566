#include "episode_source.h"

#include "action_file.h"

#include <filesystem>
#include <stdexcept>

#include "cfd/grid.h"
#include "config_load.h"
#include "network_policy.h"
#include "number_list.h"
#include "policy_file.h"

namespace fishrl::tools {

void add_episode_options(CLI::App& app, EpisodeOptions& o) {
  app.add_option("--config", o.config, "RunConfig with env { fish { ... } }")->required();
  app.add_option("--resolution", o.resolution, "cells per fish length (overrides env.fish.resolution)")
      ->check(CLI::Range(8u, 512u));
  app.add_option(
         "--cfl", o.cfl,
         "sub-step CFL number (overrides env.fish.cfl; at the default 0.8 halving the step moves a smooth "
         "gait's C_T by < 2 %, while a jerky motion on a coarse grid also needs --min-substeps, docs/cfd.md)")
      ->check(CLI::Range(0.05, 2.0));
  app.add_option(
         "--min-substeps", o.min_substeps,
         "sub-steps per control step at least (overrides env.fish.min_substeps; the CFL limit may ask "
         "for more)")
      ->check(CLI::Range(1u, 64u));
  app.add_option("--blend-tau", o.blend_tau,
                 "BDIM band relaxation time in h/U (overrides env.fish.blend_tau; 0: a full relaxation every "
                 "step)")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--blend-integrator", o.blend_integrator,
                 "euler or exponential (overrides env.fish.blend_integrator: how each map relaxes the band; "
                 "exponential converges steadily in the sub-step, without Euler's bump at dt = tau)")
      ->check(CLI::IsMember({"euler", "exponential"}));
  app.add_option(
         "--threads", o.threads,
         "flow-solver threads, 1..256 (default 1); the numbers are bit-identical for every count, the "
         "policy stays on one thread")
      ->check(CLI::Range(1, cfd::kMaxThreads));
  auto* gait = app.add_option(
      "--gait", o.gait, "trig gait A1,A2,A3,A4,OMEGA,P1,P2,P3,P4 (radians per step, L per step, rad/time)");
  auto* ckpt =
      app.add_option("--checkpoint", o.checkpoint,
                     "trained policy instead of --gait: a checkpoint (.fishckpt), a run directory (its "
                     "latest checkpoint) or a weights blob; acts with the policy mean");
  auto* acts = app.add_option("--actions", o.actions,
                              "replay an action file instead: one step a line, 4 numbers (dtheta_1..3 in "
                              "radians, dy in L), the last held after the file ends");
  gait->excludes(ckpt);
  gait->excludes(acts);
  ckpt->excludes(acts);
}

TrigGait parse_gait(const std::string& text) {
  const auto g = parse_number_list(text, "--gait");
  if (g.size() != 9)
    throw std::invalid_argument("--gait needs 9 numbers: A1,A2,A3,A4,OMEGA,P1,P2,P3,P4 (got " +
                                std::to_string(g.size()) + ")");
  if (g[4] < 0) throw std::invalid_argument("--gait: OMEGA (the 5th number) must be >= 0");
  TrigGait gait;
  for (int i = 0; i < 4; ++i) gait.add_amplitude(g[i]), gait.add_phase(g[5 + i]);
  gait.set_omega(g[4]);
  return gait;
}

EpisodeSource make_episode_source(const EpisodeOptions& o) {
  if (int(!o.gait.empty()) + int(!o.checkpoint.empty()) + int(!o.actions.empty()) != 1)
    throw std::invalid_argument("give one of --gait A1,...,P4, --checkpoint FILE or --actions FILE");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(o.config, ec))
    throw std::invalid_argument("--config " + o.config + ": no such file");
  EpisodeSource s;
  s.cfg = load_config_file(o.config);
  if (!s.cfg.env().has_fish()) throw std::invalid_argument("--config " + o.config + ": env.fish is not set");
  if (o.resolution) s.cfg.mutable_env()->mutable_fish()->set_resolution(o.resolution);
  if (o.cfl > 0) s.cfg.mutable_env()->mutable_fish()->set_cfl(o.cfl);
  if (o.blend_tau >= 0) s.cfg.mutable_env()->mutable_fish()->set_blend_tau(o.blend_tau);
  if (o.min_substeps) s.cfg.mutable_env()->mutable_fish()->set_min_substeps(o.min_substeps);
  if (!o.blend_integrator.empty())
    s.cfg.mutable_env()->mutable_fish()->set_blend_integrator(
        o.blend_integrator == "exponential" ? FishConfig::EXPONENTIAL : FishConfig::EULER);
  try {
    EnvRuntime runtime;
    runtime.flow_threads = o.threads;
    s.env = make_env(s.cfg.env(), runtime);
  } catch (const std::invalid_argument& e) {
    if (!o.resolution) throw;
    throw std::invalid_argument("--resolution " + std::to_string(o.resolution) + ": " + e.what());
  }
  if (!o.gait.empty()) {
    s.gait = parse_gait(o.gait);
    s.policy = make_trig_gait(*s.gait, s.env->act_dim(), s.env->action_low(), s.env->action_high());
    s.policy_name = "gait";
  } else if (!o.actions.empty()) {
    s.policy = read_action_file(o.actions, s.env->act_dim());
    s.policy_name = "actions";
  } else {
    wire::Weights w;
    try {
      w = load_policy_weights(o.checkpoint, s.cfg);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("--checkpoint ") + e.what());
    }
    wire::NetworkPolicy spec;
    spec.set_weights_version(w.version());
    spec.set_deterministic(true);
    init_worker_threads();
    try {
      // The worker's own adapter, so the tool acts exactly as a worker in an evaluation episode would.
      s.policy = network_policy_factory()(w, spec, *s.env);
    } catch (const std::exception& e) {
      throw std::runtime_error("--checkpoint " + o.checkpoint + ": " + e.what());
    }
    s.policy_name = o.checkpoint;
  }
  return s;
}

}  // namespace fishrl::tools
