// fishrl-gaits: the gait search (docs/gait-search.md) as its own command: a learner daemon whose job is
// GAITS whatever the config's job.mode says. Rerun with the same --run-dir to continue a stopped search.
// With --alpha/--beta and no --config it runs nothing: it ranks a finished search for that preference.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>

#include "config_load.h"
#include "gait_rescore.h"
#include "gaits_job.h"
#include "learner_run.h"
#include "log.h"
#include "run_dir_guard.h"

namespace {

// A finished search ranked by return under another preference (gait_rescore.h): a table of the best, and
// every row re-scored into `out` (gaits.csv's format) if given.
int rank_for(const std::string& dir, std::optional<double> alpha, std::optional<double> beta, size_t top,
             const std::string& out) {
  fishrl::EnvConfig env = fishrl::load_config_file(dir + "/config.pbtxt").env();
  if (alpha) env.mutable_fish()->set_alpha(*alpha);
  if (beta) env.mutable_fish()->set_beta(*beta);
  const fishrl::SearchForPreference s = fishrl::read_search_for(dir, env);
  if (!s.note.empty()) spdlog::info("{}", s.note);
  const fishrl::GaitsCsv before = fishrl::read_gaits_csv(dir + "/gaits.csv");
  std::map<uint64_t, size_t> rank_before;
  {
    const auto b = fishrl::best_gait_results(before, fishrl::GaitRank::kReturn, before.rows.size(),
                                             fishrl::GaitStages::kAll);
    for (size_t k = 0; k < b.size(); ++k) rank_before[b[k].gait.index] = k + 1;
  }
  // Every gait the search ran, the optimiser's too (their stage says which).
  const auto best =
      fishrl::best_gait_results(s.csv, fishrl::GaitRank::kReturn, top, fishrl::GaitStages::kAll);
  std::printf(
      "best %zu of %zu gaits of %s by return with alpha %g beta %g (the search's: alpha %g beta %g)\n",
      best.size(), s.csv.rows.size(), dir.c_str(), s.now.alpha, s.now.beta, s.search.alpha, s.search.beta);
  std::printf("%5s %6s %12s %8s %8s %8s %14s  %s\n", "rank", "gait", "return", "C_T", "C_P", "eta",
              "search's rank", "stage");
  for (size_t k = 0; k < best.size(); ++k) {
    const auto& r = best[k];
    std::printf("%5zu %6llu %12.2f %8.4f %8.4f %8.4f %14zu  %s\n", k + 1, (unsigned long long)r.gait.index,
                r.ret, r.ct, r.cp, r.eta, rank_before[r.gait.index], r.stage.c_str());
  }
  if (!out.empty()) {
    std::vector<const fishrl::GaitResult*> rows;
    for (auto& r : s.csv.rows) rows.push_back(&r);
    fishrl::write_gaits_file(out, rows);
    spdlog::info("wrote the {} gaits with their re-scored returns to {}", rows.size(), out);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  setenv("OPENBLAS_NUM_THREADS", "1", 0);
  CLI::App app{
      "fishrl-gaits: brute-force search over trig gaits through the workers -> gaits.csv, pareto.csv; or, "
      "with --alpha/--beta, a finished search ranked for another reward preference"};
  std::string config_path, run_dir, bind, level = "info", out;
  std::optional<double> alpha, beta;
  size_t top = 10;
  auto* cfg_opt = app.add_option("--config", config_path,
                                 "RunConfig with env { fish {...} } and job { gait_search {...} }");
  app.add_option(
         "--run-dir", run_dir,
         "gaits.csv, pareto.csv, capture.fishrec; one of the same search is continued, one of another "
         "run refused")
      ->required();
  app.add_option("--bind", bind, "ZeroMQ endpoint to bind, overrides network.bind");
  auto* a_opt =
      app.add_option("--alpha", alpha,
                     "rank the finished search in --run-dir by return with this alpha (its captured "
                     "rewards re-weighed; nothing runs)")
          ->excludes(cfg_opt)
          ->check(CLI::NonNegativeNumber);
  auto* b_opt = app.add_option("--beta", beta, "the same with this beta")
                    ->excludes(cfg_opt)
                    ->check(CLI::NonNegativeNumber);
  app.add_option("--top", top, "with --alpha/--beta: how many gaits the table shows")
      ->check(CLI::PositiveNumber);
  app.add_option("--out", out,
                 "with --alpha/--beta: write every gait with its re-scored return here (gaits.csv format)");
  app.add_option("--log-level", level, "trace, debug, info, warn, error");
  CLI11_PARSE(app, argc, argv);
  fishrl::init_logging("gaits", level);
  const bool ranking = a_opt->count() || b_opt->count();
  if (!ranking && config_path.empty()) {
    std::fprintf(stderr,
                 "fishrl-gaits: --config is required to run a search (or give --alpha/--beta to rank "
                 "a finished one)\n");
    return 2;
  }
  return fishrl::guarded_main([&] {
    if (ranking) return rank_for(run_dir, alpha, beta, top, out);
    // Forced before the checks, so the GAITS rules (a fish env, a gait_search) are judged with file:line.
    fishrl::RunConfig cfg = fishrl::load_config_file(config_path, [&](fishrl::RunConfig& c) {
      c.mutable_job()->set_mode(fishrl::JobConfig::GAITS);
      if (!bind.empty()) c.mutable_network()->set_bind(bind);
    });
    fishrl::check_env_config(cfg);
    fishrl::check_run_dir(run_dir, cfg, fishrl::RunStart::kNew);  // a gait search's own dir continues
    return fishrl::serve_job(cfg, run_dir, fishrl::make_gaits_job(cfg, run_dir));
  });
}
