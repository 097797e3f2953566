// fishrl-episode: one fish episode run locally from a config and a trig gait or a trained policy; prints one
// JSON object.
//   fishrl-episode --config FILE [--resolution N] [--cfl C] [--threads N]
//                  (--gait A1,A2,A3,A4,OMEGA,P1,P2,P3,P4 | --checkpoint FILE | --actions FILE)
//                  [--csv FILE] [--snapshots T1,T2,... [--out-dir DIR]]
// --threads runs the flow solver on N threads: the same numbers as one thread, bit for bit.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>

#include "cfd/openmp_spin.h"
#include "dominant_period.h"
#include "episode_source.h"
#include "fish/fish_env.h"
#include "log.h"
#include "number_list.h"
#include "output_dir.h"
#include "snapshot_files.h"
#include "step_schedule.h"

namespace {

// Each reward term over the episode: its sum, its range and on how many steps it was not zero (a penalty
// that never fires is a finding, docs/fish.md).
struct TermStats {
  double sum = 0, min = std::numeric_limits<double>::infinity(),
         max = -std::numeric_limits<double>::infinity();
  uint32_t nonzero = 0;
  void add(double v) { sum += v, min = std::min(min, v), max = std::max(max, v), nonzero += v != 0; }
};

nlohmann::ordered_json terms_json(const std::map<std::string, TermStats>& t) {
  auto o = nlohmann::ordered_json::object();
  for (auto& [k, v] : t)
    o[k] = {{"sum", v.sum}, {"min", v.min}, {"max", v.max}, {"steps_nonzero", v.nonzero}};
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fishrl-episode: run one fish episode locally and print its figures as JSON"};
  fishrl::tools::EpisodeOptions eo;
  std::string csv, snapshots_text, out_dir = ".";
  fishrl::tools::add_episode_options(app, eo);
  app.add_option("--csv", csv,
                 "per-step CSV: q, actions, reward terms, per-link forces and power parts, pressures");
  app.add_option("--snapshots", snapshots_text,
                 "episode times T1,T2,...: at the first control step ending at or after each, write the flow "
                 "as snapshot_tT.vti (VTK image data) and snapshot_tT.png (vorticity)");
  app.add_option("--out-dir", out_dir, "directory for the snapshots (created if missing)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  fishrl::cfd::short_openmp_spin(argv, eo.threads);
  fishrl::init_logging("episode", "warn");
  try {
    auto src = fishrl::tools::make_episode_source(eo);
    auto& env = src.env;
    auto* fish = dynamic_cast<fishrl::fish::FishEnv*>(env.get());
    const double dt = env->control_dt();
    const uint32_t max_steps = src.cfg.env().max_steps();
    fishrl::tools::StepSchedule schedule;
    if (!snapshots_text.empty()) {
      auto times = fishrl::tools::parse_number_list(snapshots_text, "--snapshots");
      for (double t : times) {
        if (t < 0) throw std::invalid_argument(fmt::format("--snapshots: times must be >= 0 (got {})", t));
        if (t > max_steps * dt * (1 + 1e-9))
          throw std::invalid_argument(fmt::format(
              "--snapshots: {} is after the episode's end at {} (env.max_steps {} x control_dt {})", t,
              max_steps * dt, max_steps, dt));
      }
      fishrl::tools::ensure_output_dir(out_dir);
      schedule = fishrl::tools::StepSchedule(times, dt);
    }
    std::ofstream out;
    if (!csv.empty()) {
      out.open(csv);
      if (!out) throw std::invalid_argument("--csv " + csv + ": cannot be written");
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto obs = env->reset(src.cfg.seed());
    src.policy->reset(src.cfg.seed());
    double ret = 0;
    uint32_t steps = 0;
    std::string early;
    bool header = false;
    std::vector<double> theta3;  // for the dominant period when no omega is known
    std::vector<std::string> written;
    std::map<std::string, TermStats> terms;
    for (bool done = false; !done; ++steps) {
      auto a = src.policy->act(obs, steps, steps * dt);
      auto r = env->step(a.action);
      ret += r.reward;
      for (auto& [k, v] : r.reward_terms) terms[k].add(v);
      if (out) {
        if (!header) {
          out << "step,t";
          for (size_t i = 0; i < obs.size(); ++i) out << ",obs_" << i;
          for (size_t i = 0; i < a.action.size(); ++i) out << ",action_" << i;
          out << ",reward";
          for (auto& [k, v] : r.reward_terms) out << ",r_" << k;
          for (auto& [k, v] : r.info) out << "," << k;
          out << "\n";
          header = true;
        }
        out << steps << ',' << (steps + 1) * dt;
        for (float v : r.obs) out << ',' << v;
        for (float v : a.action) out << ',' << v;
        out << ',' << r.reward;
        for (auto& [k, v] : r.reward_terms) out << ',' << v;
        for (auto& [k, v] : r.info) out << ',' << v;
        out << "\n";
      }
      if (fish) theta3.push_back(fish->state().theta_rad[2]);
      for (std::size_t i : schedule.due((steps + 1) * dt)) {
        if (!fish) throw std::invalid_argument("--snapshots needs a fish environment");
        for (auto& f : fishrl::tools::write_flow_snapshot(fish->flow(), out_dir, schedule.times()[i]))
          written.push_back(f);
      }
      obs = r.obs;
      done = r.terminated || r.truncated;
      if (r.terminated) early = r.early_stop;
    }
    for (std::size_t i : schedule.pending())
      spdlog::warn("--snapshots: the episode ended (step {}) before t = {}: no snapshot", steps,
                   schedule.times()[i]);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    auto m = env->episode_metrics();
    // St = L* / (T U) = 1 / T here. The environment's own figure (a whole-period window) comes first; a gait
    // has one omega for every degree of freedom, T = 2 pi / omega; a network has no omega, so its period is
    // the dominant one of theta_3.
    double st = 0;
    if (auto it = m.find("st"); it != m.end())
      st = it->second;
    else if (src.gait)
      st = src.gait->omega() / (2 * std::numbers::pi);
    else
      st = fishrl::tools::dominant_period(theta3, dt).frequency;
    // Non-finite figures print as null (nlohmann's rule), so the line always parses.
    nlohmann::ordered_json line = {
        {"ct", m["ct"]},
        {"cl", m["cl"]},
        {"cp", m["cp"]},
        {"eta", m["eta"]},
        {"st", st},
        {"return", ret},
        {"steps", steps},
        {"early_stop", early.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(early)},
        {"wall_s", std::round(wall * 1000) / 1000},
        {"resolution", src.cfg.env().fish().resolution()},
        {"cfl", src.cfg.env().fish().cfl()},
        {"min_substeps", src.cfg.env().fish().min_substeps()},
        {"blend_integrator", src.cfg.env().fish().blend_integrator() == fishrl::FishConfig::EXPONENTIAL
                                 ? "exponential"
                                 : "euler"},
        {"metrics", m},
        {"reward_terms", terms_json(terms)}};
    if (!snapshots_text.empty()) line["snapshots"] = written;
    std::printf("%s\n", line.dump().c_str());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
