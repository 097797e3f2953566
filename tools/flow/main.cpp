// fishrl-flow: the flow analysis of one fish episode (paper figures "ana", "iteration" b1, "pareto" b2-b3).
//   fishrl-flow --config FILE [--resolution N] [--threads N] (--gait A1,...,P4 | --checkpoint FILE)
//               [--out-dir DIR] [--times T1,T2,...] [--vorticity-range W] [--arrow-scale S]
//               [--pixels-per-cell N] [--python PY]
// --threads runs the flow solver on N threads (the same numbers as one thread, bit for bit).
// Writes vorticity_t*.png, wake_profiles.csv/.png, energy_per_link.csv/.png, energy_per_link_period.csv,
// midline.csv/.png and motion.csv into DIR and prints a JSON summary on stdout. See docs/flow-analysis.md.
#include <spdlog/fmt/fmt.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "analysis_window.h"
#include "cfd/openmp_spin.h"
#include "energy_per_link.h"
#include "episode_pass.h"
#include "episode_source.h"
#include "fish_shape.h"
#include "flow_frame.h"
#include "line_plots.h"
#include "log.h"
#include "midline.h"
#include "number_list.h"
#include "output_dir.h"
#include "snapshot_files.h"
#include "step_schedule.h"
#include "vorticity_image.h"
#include "wake_profiles.h"

using namespace fishrl;

namespace {

// What one pass over the episode collects from the flow (everything else comes from the trace).
struct FlowSamples {
  std::vector<flow::FlowFrame> frames;
  std::optional<flow::WakeProfiles> wake;
  std::vector<std::size_t> missed;  // requested image times the episode did not reach
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "fishrl-flow: vorticity and surface pressure, wake profiles, energy per link and midline of one "
      "fish episode"};
  tools::EpisodeOptions eo;
  std::string out_dir = ".", times_text, python;
  flow::ImageStyle style;
  int per_side = 8;
  tools::add_episode_options(app, eo);
  app.add_option("--out-dir", out_dir, "directory for the pictures and CSVs (created if missing)")
      ->capture_default_str();
  app.add_option("--times", times_text,
                 "episode times T1,T2,... of the vorticity pictures (default: 4 evenly spaced phases of the "
                 "last whole period)");
  app.add_option("--vorticity-range", style.vorticity_range,
                 "colour scale +-W in U/L* (default: from the flow)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--arrow-scale", style.arrow_scale,
                 "pressure arrow length in L* per unit C_p (default: the largest |C_p| draws L*/6)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--pixels-per-cell", style.pixels_per_cell,
                 "picture pixels per grid cell (default: ~900 wide)")
      ->check(CLI::Range(0, 64));
  app.add_option("--stations", per_side, "pressure arrows per side of each link")
      ->check(CLI::Range(1, 200))
      ->capture_default_str();
  app.add_option("--python", python, "python with matplotlib for the line plots (default: found on its own)");
  bool no_plots = false;
  app.add_flag("--no-line-plots", no_plots, "write the CSVs only, skip the matplotlib line plots");
  CLI11_PARSE(app, argc, argv);
  cfd::short_openmp_spin(argv, eo.threads);
  init_logging("flow", "warn");
  try {
    const auto wall0 = std::chrono::steady_clock::now();
    auto src = tools::make_episode_source(eo);
    auto* env = dynamic_cast<fish::FishEnv*>(src.env.get());
    if (!env) throw std::invalid_argument("--config " + eo.config + ": fishrl-flow needs env.fish");
    const double dt = env->control_dt();
    const uint32_t max_steps = src.cfg.env().max_steps();
    std::vector<double> user_times;
    if (!times_text.empty()) {
      user_times = tools::parse_number_list(times_text, "--times");
      for (double t : user_times) {
        if (t < 0) throw std::invalid_argument(fmt::format("--times: times must be >= 0 (got {})", t));
        if (t > max_steps * dt * (1 + 1e-9))
          throw std::invalid_argument(
              fmt::format("--times: {} is after the episode's end at {} (env.max_steps {} x control_dt {})",
                          t, max_steps * dt, max_steps, dt));
      }
    }
    tools::ensure_output_dir(out_dir);
    const flow::FishShape shape(src.cfg.env().fish());

    // One pass: the trace of every step, and from the flow the wake lines inside the window and the frames at
    // the picture times. The window must be known before the pass; a gait's is (its omega and the time
    // limit), a network's period only after it, so that (and an early stop) costs a second, identical pass.
    auto run = [&](const flow::AnalysisWindow& w, FlowSamples& out) {
      const auto times = user_times.empty() ? flow::phase_times(w, 4) : user_times;
      tools::StepSchedule sched(times, dt);
      out = FlowSamples{};
      auto tr = flow::run_episode_pass(src, *env, [&](const flow::StepRecord& s, const fish::FishEnv& e) {
        if (!out.wake) out.wake.emplace(shape, e.flow());
        if (s.step >= w.first_step && s.step <= w.last_step) out.wake->add(e.flow());
        for (std::size_t i : sched.due(s.t))
          out.frames.push_back(flow::capture_frame(e, shape, s.t, times[i], per_side));
      });
      out.missed = sched.pending();
      for (std::size_t i : out.missed)
        spdlog::warn("the episode ended at t = {} before the picture time {}: no picture",
                     tr.steps.size() * dt, times[i]);
      return tr;
    };
    auto window_of = [&](const flow::EpisodeTrace& tr) {
      std::vector<double> th3;
      for (const auto& s : tr.steps) th3.push_back(s.q.theta_rad[2]);
      return flow::last_whole_period(flow::motion_period(src.gait, th3, dt), uint32_t(tr.steps.size()), dt);
    };
    FlowSamples samples;
    flow::EpisodeTrace trace;
    flow::AnalysisWindow window;
    int passes = 0;
    if (src.gait && src.gait->omega() > 0) {
      window = flow::last_whole_period(flow::motion_period(src.gait, {}, dt), max_steps, dt);
      trace = run(window, samples);
      ++passes;
    }
    if (passes == 0 || trace.steps.size() != max_steps) {
      flow::EpisodeTrace first;
      if (passes == 0) {
        first = flow::run_episode_pass(src, *env);
        ++passes;
      } else {
        first = trace;
      }
      window = window_of(first);
      trace = run(window, samples);
      ++passes;
      if (trace.steps.size() != first.steps.size() ||
          trace.steps.back().q.theta_rad != first.steps.back().q.theta_rad)
        spdlog::warn("the second pass differs from the first (non-deterministic policy or solver?)");
    }
    if (!window.whole_period)
      spdlog::warn(
          "the episode ({} steps) is shorter than one period ({}): averages are over the whole episode",
          trace.steps.size(), window.period);
    if (window.period_source == "dft theta_3")
      spdlog::info("period {} from the dominant frequency of theta_3", window.period);

    std::vector<std::string> files;
    auto path = [&](const std::string& name) { return (std::filesystem::path(out_dir) / name).string(); };
    auto wrote = [&](bool ok, const std::string& p) {
      if (!ok) throw std::runtime_error(p + ": cannot be written");
      files.push_back(p);
    };
    // Vorticity pictures, one colour range and arrow scale for all.
    style = flow::resolve_style(style, samples.frames, shape);
    auto images = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < samples.frames.size(); ++i) {
      const auto& f = samples.frames[i];
      const std::string p = path("vorticity_" + tools::time_tag(f.t) + ".png");
      if (i > 0 && samples.frames[i - 1].t == f.t) continue;  // two times on one step: one picture
      wrote(flow::write_vorticity_png(f, shape, style, p), p);
      images.push_back({{"file", p},
                        {"t", f.t},
                        {"requested", f.requested},
                        {"phase", std::fmod(f.t, window.period) / window.period}});
    }
    wrote(samples.wake->write_csv(path("wake_profiles.csv")), path("wake_profiles.csv"));
    const flow::LinkEnergy energy = flow::window_energy(trace, window);
    wrote(flow::write_energy_series_csv(trace, window, path("energy_per_link.csv")),
          path("energy_per_link.csv"));
    wrote(flow::write_energy_period_csv(energy, path("energy_per_link_period.csv")),
          path("energy_per_link_period.csv"));
    wrote(flow::write_midline_csv(trace, window, shape, path("midline.csv")), path("midline.csv"));
    wrote(flow::write_motion_csv(trace, window, shape, path("motion.csv")), path("motion.csv"));

    bool plotted = false;
    if (!no_plots) {
      const auto script = flow::find_plot_script();
      const auto py = flow::find_matplotlib_python(python);
      if (!script)
        spdlog::warn(
            "plot_flow.py not found next to the executable, in ../share/fishrl or in the source tree: CSVs "
            "written, PNG "
            "line plots skipped");
      else if (!py)
        spdlog::warn(
            "no python3 with matplotlib (try --python or FISHRL_PYTHON): CSVs written, PNG line plots "
            "skipped");
      else if (!(plotted = flow::run_plot_script(*py, *script, out_dir)))
        spdlog::warn("{} {} failed: CSVs written, PNG line plots skipped", *py, *script);
    }
    if (plotted)
      for (const char* n : {"wake_profiles.png", "energy_per_link.png", "midline.png"})
        files.push_back(path(n));

    // Summary.
    auto m = trace.metrics;
    double st = 0;
    std::string st_source;
    if (auto it = m.find("st"); it != m.end())
      st = it->second, st_source = "env";
    else if (window.period_source != "none (whole episode)")
      st = 1.0 / window.period, st_source = window.period_source;  // St = L* / (T U) with L* = U = 1
    auto wake = nlohmann::ordered_json::array();
    for (std::size_t l = 0; l < samples.wake->lines().size(); ++l) {
      const auto w = samples.wake->stats(l);
      wake.push_back({{"line", fmt::format("{}L", samples.wake->lines()[l].k)},
                      {"x", w.x},
                      {"u_min", w.u_min},
                      {"y_min", w.y_min},
                      {"u_max", w.u_max},
                      {"y_max", w.y_max},
                      {"u_centre", w.u_centre},
                      {"flux_deficit", w.flux_deficit},
                      {"u_far", w.u_far}});
    }
    auto energy_json = nlohmann::ordered_json::object();
    auto parts = [](const double* v) {
      return nlohmann::ordered_json{
          {"x", v[0]}, {"y", v[1]}, {"rot", v[2]}, {"total", v[3]}, {"total_substeps", v[4]}};
    };
    std::array<double, 5> all{};
    for (int k = 0; k < 3; ++k) {
      const double v[5] = {energy.x[k], energy.y[k], energy.rot[k], energy.total[k],
                           energy.total_substeps[k]};
      for (int p = 0; p < 5; ++p) all[p] += v[p];
      energy_json[fmt::format("link_{}", k + 1)] = parts(v);
    }
    energy_json["all"] = parts(all.data());
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    // Non-finite figures print as null (nlohmann's rule), so the line always parses.
    const nlohmann::ordered_json out = {
        {"ct", m["ct"]},
        {"cl", m["cl"]},
        {"cp", m["cp"]},
        {"eta", m["eta"]},
        {"st", st},
        {"st_source", st_source},
        {"return", trace.episode_return},
        {"steps", trace.steps.size()},
        {"early_stop",
         trace.early_stop.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(trace.early_stop)},
        {"policy", src.policy_name},
        {"period", window.period},
        {"period_source", window.period_source},
        {"window",
         {{"t0", window.t0},
          {"t1", window.t1},
          {"steps", window.last_step - window.first_step + 1},
          {"whole_period", window.whole_period}}},
        {"passes", passes},
        {"tail_x_mean", flow::mean_tail_x(trace, window, shape)},
        {"wake", wake},
        {"energy", energy_json},
        {"images", images},
        {"vorticity_range", style.vorticity_range},
        {"arrow_scale", style.arrow_scale},
        {"line_plots", plotted},
        {"files", files},
        {"wall_s", std::round(wall * 1000) / 1000}};
    std::printf("%s\n", out.dump().c_str());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
