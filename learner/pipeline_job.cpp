#include "pipeline_job.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <optional>

#include "bc_job.h"
#include "checkpoint.h"
#include "episode_specs.h"
#include "eval_job.h"
#include "eval_sequence.h"
#include "gait_rescore.h"
#include "gaits_csv.h"
#include "gaits_job.h"
#include "pareto.h"
#include "ppo_job.h"
#include "refined_config.h"
#include "run_summary.h"

namespace fishrl {
namespace {

// The summary's two trig baselines: the best gait of the search's first stage (its own budget), and the best
// of the first stage and the optimiser together (job.gait_search.optimiser: the episodes PPO has).
constexpr const char* kBestGait = "best trig gait";
constexpr const char* kEqualBudgetGait = "best trig gait (equal budget)";

// `failure` (empty if every episode ran) marks the result failed only when no episode ran: the evaluation
// episodes are the same deterministic episode, so one that ran is the result.
EvalResult from_summary(const std::string& label, const std::string& what,
                        const std::vector<wire::EpisodeSummary>& eps, const std::string& failure) {
  EvalResult r;
  r.label = label, r.what = what;
  if (!failure.empty()) spdlog::warn("pipeline: {} ({}): {}", label, what, failure);
  if (eps.empty()) {
    r.failed = failure.empty() ? "no evaluation episode ran" : failure;
    return r;
  }
  // Mean over the evaluation episodes (one is enough: fish and deterministic policy are deterministic).
  for (auto& s : eps) {
    r.ret += s.episode_return() / double(eps.size());
    for (auto& [k, v] : s.metrics()) r.metrics[k] += v / double(eps.size());
  }
  r.steps = eps.front().steps();
  r.early_stop = eps.front().early_stop();
  return r;
}

// One trig gait, leased once: the summary's baseline when there was no search, and the best gait again on
// a finer grid.
class GaitEvalJob final : public Job {
 public:
  GaitEvalJob(const RunConfig& cfg, const TrigGait& gait, EvalDone done)
      : cfg_(cfg), gait_(gait), done_cb_(std::move(done)) {}
  std::string name() const override { return "eval-gait"; }
  void poll(LeaseTable& table, double) override {
    if (queued_) return;
    episode_ = table.add_episode(
        episode_spec(cfg_, gait_policy(gait_), episode_seed(SeedStream::kEval, cfg_.seed(), 0), "eval-gait"));
    queued_ = true;
  }
  // Only its own episode (see EvalJob::on_episode).
  void on_episode(CompletedEpisode&& ep) override {
    if (ep.spec.episode_id() == episode_) results_.push_back(ep.summary);
  }
  void on_abandoned(const wire::EpisodeSpec& spec, const std::string& reason) override {
    if (spec.episode_id() == episode_)
      failure_ = "evaluation failed: its episode was abandoned (" + reason + ")";
  }
  bool done() const override { return !results_.empty() || !failure_.empty(); }
  std::string status(double) const override {
    return failure_.empty() ? "evaluating the reference gait" : failure_;
  }
  void on_shutdown() override {
    if (done_cb_) done_cb_(results_, failure_), done_cb_ = nullptr;
  }

 private:
  RunConfig cfg_;
  TrigGait gait_;
  EvalDone done_cb_;
  bool queued_ = false;
  uint64_t episode_ = 0;
  std::vector<wire::EpisodeSummary> results_;
  std::string failure_;
};

class PipelineJob final : public Job {
 public:
  // resume: continue a run dir a killed pipeline left: the search skips finished gaits (it always does), a
  // finished BC (its checkpoint exists; it is written only at the end) is not redone, PPO continues from its
  // latest checkpoint; the evaluations (one episode each) run again.
  PipelineJob(const RunConfig& cfg, const std::string& run_dir, bool resume) : cfg_(cfg), run_dir_(run_dir) {
    const bool bc_done = resume && !ppo::latest_checkpoint(run_dir + "/bc").empty();
    const bool ppo_started = resume && !ppo::latest_checkpoint(run_dir).empty();
    gait_dir_ = cfg.job().bc_gait_run();
    if (gait_dir_.empty() && cfg.job().has_gait_search()) {
      gait_dir_ = run_dir;
      stages_.push_back({"gait search", [this] { return make_gaits_job(cfg_, run_dir_); }});
    }
    if (bc_done)
      spdlog::info("pipeline: resuming {}: BC finished before ({}), not redone", run_dir,
                   ppo::latest_checkpoint(run_dir + "/bc"));
    if (cfg.job().pipeline_bc() && !bc_done) {
      stages_.push_back({"BC", [this] {
                           RunConfig c = cfg_;
                           if (!gait_dir_.empty()) c.mutable_job()->set_bc_gait_run(gait_dir_);
                           return make_bc_job(c, run_dir_);
                         }});
    }
    if (cfg.job().pipeline_bc()) {
      stages_.push_back({"eval BC start", [this] {
                           const std::string ck = ppo::latest_checkpoint(run_dir_ + "/bc");
                           return make_eval_job(
                               cfg_, ck, cfg_.job().eval_episodes(), [this, ck](auto& eps, auto& failure) {
                                 results_.push_back(from_summary("BC start", ck, eps, failure));
                               });
                         }});
    }
    stages_.push_back(
        {"PPO", [this, ppo_started] {
           if (ppo_started) return make_ppo_job(cfg_, PpoJobOptions{run_dir_, true, ""});
           return make_ppo_job(
               cfg_, PpoJobOptions{run_dir_, false, cfg_.job().pipeline_bc() ? run_dir_ + "/bc" : ""});
         }});
    stages_.push_back({"eval PPO checkpoints", [this] { return make_checkpoint_evals(); }});
    if (gait_dir_.empty() && cfg.job().has_gait())
      stages_.push_back(
          {"eval reference gait", [this] {
             return std::make_unique<GaitEvalJob>(cfg_, cfg_.job().gait(), [this](auto& eps, auto& failure) {
               results_.insert(results_.begin(),
                               from_summary(kBestGait, "job.gait (reference)", eps, failure));
             });
           }});
    for (uint32_t f : cfg.job().refine_factors())
      if (f < 2 || uint64_t(f) * cfg.env().fish().resolution() > 512)
        throw std::invalid_argument(fmt::format(
            "job.refine_factors: {} x env.fish.resolution {} must be a factor >= 2 giving at most 512 cells "
            "per L*",
            f, cfg.env().fish().resolution()));
    if (cfg.job().refine_factors_size() > 0 || !gait_dir_.empty())
      stages_.push_back({"refinement check", [this] { return make_refinement_evals(); }});
  }

  std::string name() const override { return "pipeline"; }

  void poll(LeaseTable& table, double now_s) override {
    if (finished_) return;
    if (!stage_ || stage_->done()) {
      if (stage_) {
        stage_->on_shutdown();  // checkpoints, result callbacks
        times_.push_back({stages_[next_ - 1].name, now_s - stage_start_s_});
        spdlog::info("pipeline: {} finished in {:.0f} s", stages_[next_ - 1].name, now_s - stage_start_s_);
      }
      if (next_ == stages_.size()) {
        finish();
        return;
      }
      spdlog::info("pipeline: stage {}/{}: {}", next_ + 1, stages_.size(), stages_[next_].name);
      stage_start_s_ = now_s;
      stage_ = stages_[next_++].make();
    }
    stage_->poll(table, now_s);
  }
  void on_episode(CompletedEpisode&& ep) override {
    if (stage_) stage_->on_episode(std::move(ep));
  }
  // The stage decides (gaits: a failed row; PPO: a replacement; evaluations: a failed result in the summary);
  // a stage that cannot go on fails the pipeline.
  void on_abandoned(const wire::EpisodeSpec& spec, const std::string& reason) override {
    if (stage_) stage_->on_abandoned(spec, reason);
  }
  bool done() const override { return finished_; }
  std::string failure() const override {
    const std::string f = stage_ ? stage_->failure() : "";
    return f.empty() ? f : stages_[next_ - 1].name + ": " + f;
  }
  const wire::Weights* weights(uint64_t v) const override { return stage_ ? stage_->weights(v) : nullptr; }
  uint64_t latest_weights_version() const override { return stage_ ? stage_->latest_weights_version() : 0; }
  // The current stage's progress, named "gait search (1/5)"; the ETA is that stage's.
  JobProgress progress(double now_s) const override {
    if (finished_) return {"pipeline finished", 1.0, 0.0};
    JobProgress p = stage_ ? stage_->progress(now_s) : JobProgress{};
    p.stage = fmt::format("{} ({}/{})", stages_[next_ - 1].name, next_, stages_.size());
    return p;
  }

  std::string status(double now_s) const override {
    if (finished_) return "pipeline finished";
    return fmt::format("[{} {}/{}] {}", stages_[next_ - 1].name, next_, stages_.size(),
                       stage_ ? stage_->status(now_s) : "");
  }
  void on_shutdown() override {
    if (stage_ && !finished_) stage_->on_shutdown();  // SIGTERM mid-stage: save what that stage holds
  }

 private:
  struct Stage {
    std::string name;
    std::function<std::unique_ptr<Job>()> make;
  };

  // Every kept PPO checkpoint (and best.fishckpt, the best by training return) is evaluated: the fish and a
  // deterministic policy are deterministic, so each evaluation is that policy's exact return on this
  // environment, and "PPO final" is the best of them (model selection on the objective itself); "PPO last"
  // is the last checkpoint.
  std::unique_ptr<Job> make_checkpoint_evals() {
    namespace fs = std::filesystem;
    std::vector<std::string> cks;
    for (auto& e : fs::directory_iterator(run_dir_)) {
      const std::string n = e.path().filename().string();
      if ((n.rfind("ckpt_", 0) == 0 || n == "best.fishckpt") && e.path().extension() == ".fishckpt")
        cks.push_back(e.path().string());
    }
    std::sort(cks.begin(), cks.end());
    last_ckpt_ = ppo::latest_checkpoint(run_dir_);
    std::vector<EvalSequenceJob::Eval> evals;
    for (const auto& ck : cks)
      evals.push_back({[this, ck] {
        return make_eval_job(cfg_, ck, cfg_.job().eval_episodes(), [this, ck](auto& eps, auto& failure) {
          ppo_evals_.push_back(from_summary("PPO", ck, eps, failure));
        });
      }});
    return std::make_unique<EvalSequenceJob>(std::move(evals));
  }

  // "PPO final": as for the gaits (pareto.h), chosen among policies that swim to the time limit. An episode
  // cut short by a limit is not a gait; measured: TPPO's best return on 200-step episodes was a sideways
  // slide into the wall (C_T 0.84 at C_L 3.6) that a longer episode would lose. `full` counts those.
  const EvalResult* choose_final(size_t& full) const {
    const EvalResult* best = nullptr;
    full = 0;
    for (auto& e : ppo_evals_) full += e.failed.empty() && e.early_stop.empty();
    for (auto& e : ppo_evals_)
      if (e.failed.empty() && (full == 0 || e.early_stop.empty()) && (!best || e.ret > best->ret)) best = &e;
    return best;
  }

  // The search's rows as this run's preference ranks them (a search of another alpha, beta in this env is
  // re-scored: gait_rescore.h). Read once, when first asked: the search is finished by then (it is the first
  // stage), and re-scoring reads its whole capture.
  const SearchForPreference& search() {
    if (!search_) {
      search_ = read_search_for(gait_dir_, cfg_.env());
      if (search_->rescored)
        spdlog::info("pipeline: {}", search_->note);
      else if (!search_->note.empty())
        spdlog::warn("pipeline: {}", search_->note);
    }
    return *search_;
  }
  bool rescored() const { return search_ && search_->rescored; }

  // The search's ranking (pareto.h): by return, among gaits that ran to the time limit; the best n of the
  // first stage (the search's own budget), or of every row, the optimiser's too.
  std::vector<GaitResult> best_gait_rows(size_t n, GaitStages stages = GaitStages::kFirst) {
    if (gait_dir_.empty()) return {};
    const GaitsCsv& csv = search().csv;
    std::vector<const GaitResult*> pool;
    std::vector<GaitPerformance> perf;
    for (auto& r : csv.rows)
      if (stages == GaitStages::kAll || !r.from_optimiser())
        pool.push_back(&r), perf.push_back(r.performance());
    std::vector<GaitResult> rows;
    for (size_t i : best_gaits(perf, GaitRank::kReturn, n)) rows.push_back(*pool[i]);
    return rows;
  }

  // The equal-budget baseline: the best of the first stage and the optimiser; none when the search has no
  // optimiser rows (or no gait that ran to the time limit).
  std::optional<GaitResult> equal_budget_row() {
    if (gait_dir_.empty()) return std::nullopt;
    const auto& rows = search().csv.rows;
    if (std::none_of(rows.begin(), rows.end(), [](const GaitResult& r) { return r.from_optimiser(); }))
      return std::nullopt;
    auto best = best_gait_rows(1, GaitStages::kAll);
    return best.empty() ? std::nullopt : std::optional<GaitResult>(best.front());
  }

  // PPO's next best job.refine_checkpoints − 1 checkpoints after the final, by the training grid's return,
  // with their rank there (the final is rank 1). The pool is choose_final's: those that ran to the time
  // limit, or every evaluated one when none did.
  std::vector<std::pair<size_t, std::string>> checkpoint_runners_up(const EvalResult* final) const {
    if (!final) return {};
    std::vector<const EvalResult*> pool;
    for (auto& e : ppo_evals_)
      if (e.failed.empty() && (e.early_stop.empty() || !final->early_stop.empty())) pool.push_back(&e);
    std::stable_sort(pool.begin(), pool.end(), [](auto* a, auto* b) { return a->ret > b->ret; });
    std::vector<std::pair<size_t, std::string>> out;
    for (size_t k = 0; k < pool.size() && out.size() + 1 < cfg_.job().refine_checkpoints(); ++k)
      if (pool[k]->what != final->what) out.push_back({out.size() + 2, pool[k]->what});
    return out;
  }

  // The best gait, the BC start and the PPO final at resolution x each of job.refine_factors, and on the
  // finer grids the search's next best job.refine_gaits − 1 gaits too ("trig gait (rank k)"), since the
  // ranking changes with the grid and the refined baseline is the best of them there (run_summary.cpp).
  std::unique_ptr<Job> make_refinement_evals() {
    std::vector<EvalSequenceJob::Eval> evals;
    std::optional<TrigGait> gait;
    std::string gait_what = "job.gait (reference)";
    std::vector<GaitResult> runners_up;
    std::optional<GaitResult> equal;  // the equal-budget gait, when it is not the first stage's best
    if (cfg_.job().has_gait()) gait = cfg_.job().gait();
    try {
      std::vector<GaitResult> top = best_gait_rows(cfg_.job().refine_gaits());
      if (!top.empty()) {
        gait = top.front().gait.to_proto(), gait_what = top.front().gait.describe();
        runners_up.assign(top.begin() + 1, top.end());
      }
      equal = equal_budget_row();
      if (equal && !top.empty() && equal->gait.index == top.front().gait.index) equal.reset();
    } catch (const std::exception& e) {
      spdlog::error("pipeline: refinement check: cannot read the gait search's results: {}", e.what());
    }
    size_t full = 0;
    const EvalResult* final = choose_final(full);
    const std::string bc = cfg_.job().pipeline_bc() ? ppo::latest_checkpoint(run_dir_ + "/bc") : "";
    // Factor 1: the search's best gait again on the training grid, for the metrics gaits.csv does not keep
    // (C_T, C_P, eta with and without the viscous force); a reference job.gait has its own full evaluation.
    std::vector<uint32_t> factors;
    if (!gait_dir_.empty()) factors.push_back(1);
    factors.insert(factors.end(), cfg_.job().refine_factors().begin(), cfg_.job().refine_factors().end());
    for (uint32_t f : factors) {
      const RunConfig fine = refined_config(cfg_, f);
      const uint32_t res = fine.env().fish().resolution();
      auto keep = [this, res](const std::string& label, const std::string& what) {
        return [this, res, label, what](auto& eps, auto& failure) {
          EvalResult r = from_summary(label, what, eps, failure);
          r.resolution = res;
          if (res != cfg_.env().fish().resolution())
            refined_.push_back(r);
          else if (label == kEqualBudgetGait)
            equal_again_ = r;
          else
            gait_again_ = r;
        };
      };
      if (gait)
        evals.push_back({[fine, g = *gait, cb = keep(kBestGait, gait_what)] {
                           return std::make_unique<GaitEvalJob>(fine, g, cb);
                         },
                         false});
      if (equal)
        evals.push_back(
            {[fine, g = equal->gait.to_proto(), cb = keep(kEqualBudgetGait, equal->gait.describe())] {
               return std::make_unique<GaitEvalJob>(fine, g, cb);
             },
             false});
      if (f == 1) continue;
      for (size_t k = 0; k < runners_up.size(); ++k)
        evals.push_back(
            {[fine, g = runners_up[k].gait.to_proto(),
              cb = keep(fmt::format("trig gait (rank {})", k + 2), runners_up[k].gait.describe())] {
               return std::make_unique<GaitEvalJob>(fine, g, cb);
             },
             false});
      if (!bc.empty())
        evals.push_back({[fine, bc, cb = keep("BC start", bc), n = cfg_.job().eval_episodes()] {
          return make_eval_job(fine, bc, n, cb);
        }});
      if (final)
        evals.push_back({[fine, ck = final->what, cb = keep("PPO final", final->what),
                          n = cfg_.job().eval_episodes()] { return make_eval_job(fine, ck, n, cb); }});
      for (auto& [rank, ck] : checkpoint_runners_up(final))
        evals.push_back({[fine, ck, cb = keep(fmt::format("PPO checkpoint (rank {})", rank), ck),
                          n = cfg_.job().eval_episodes()] { return make_eval_job(fine, ck, n, cb); }});
    }
    return std::make_unique<EvalSequenceJob>(std::move(evals));
  }

  // "best trig gait (equal budget)": the best of the search's first stage and its optimiser, or why there is
  // none. When it is the first stage's best gait (the optimiser found none better), its rows are that one's.
  template <class GaitRow>
  EvalResult equal_budget_result(const std::vector<GaitResult>& top, const GaitRow& gait_row) {
    const std::optional<GaitResult> equal = equal_budget_row();
    size_t first = 0, optimised = 0;
    for (auto& r : search().csv.rows) ++(r.from_optimiser() ? optimised : first);
    if (!equal) {
      EvalResult e;
      e.label = kEqualBudgetGait, e.what = "-";
      e.failed = optimised ? "no gait of the search and its optimiser ran to the time limit"
                           : fmt::format(
                                 "no equal-budget search: {}/gaits.csv has no optimiser rows "
                                 "(job.gait_search.optimiser)",
                                 gait_dir_);
      return e;
    }
    const bool same = !top.empty() && top.front().gait.index == equal->gait.index;
    EvalResult e = gait_row(kEqualBudgetGait, *equal, same ? gait_again_ : equal_again_);
    e.what += fmt::format(" (gait {}, {}: the best of {} + {} episodes{})", equal->gait.index, equal->stage,
                          first, optimised, same ? "; the optimiser found none better" : "");
    if (same)  // the refinement check ran that gait once, as the best trig gait
      for (size_t k = 0, n = refined_.size(); k < n; ++k)
        if (refined_[k].label == kBestGait) {
          EvalResult r = refined_[k];
          r.label = kEqualBudgetGait;
          refined_.push_back(r);
        }
    return e;
  }

  void finish() {
    finished_ = true;
    stage_.reset();
    size_t full = 0;
    const EvalResult* best = choose_final(full);
    for (auto& e : ppo_evals_) {
      if (e.what == last_ckpt_) {
        EvalResult l = e;
        l.label = "PPO last";
        results_.push_back(l);
      }
    }
    if (best) {
      EvalResult f = *best;
      f.label = "PPO final";
      f.what =
          full ? fmt::format("{} (best of {} checkpoints that ran to the time limit, of {}, deterministic)",
                             best->what, full, ppo_evals_.size())
               : fmt::format(
                     "{} (every one of {} checkpoints stopped early: the best of those, deterministic)",
                     best->what, ppo_evals_.size());
      if (!full)
        spdlog::warn("pipeline: every PPO checkpoint's evaluation stopped early; PPO final is not a gait");
      results_.push_back(f);
      // The runners-up the refinement check ran again (job.refine_checkpoints), on the training grid.
      for (auto& [rank, ck] : checkpoint_runners_up(best))
        for (auto& e : ppo_evals_)
          if (e.what == ck) {
            EvalResult r = e;
            r.label = fmt::format("PPO checkpoint (rank {})", rank);
            results_.push_back(r);
          }
    } else if (!ppo_evals_.empty()) {
      EvalResult f;
      f.label = "PPO final", f.what = fmt::format("{} checkpoints", ppo_evals_.size());
      f.failed = "every checkpoint's evaluation failed (" + ppo_evals_.back().failed + ")";
      results_.push_back(f);
    }
    if (!gait_dir_.empty()) {
      try {
        const std::vector<GaitResult> top = best_gait_rows(1);
        // The row of a gait from gaits.csv; the same deterministic episode run again (`again`, the
        // refinement check's factor 1) knows every metric.
        auto gait_row = [&](const char* label, const GaitResult& best,
                            const std::optional<EvalResult>& again) {
          EvalResult e;
          e.label = label, e.what = best.gait.describe();
          if (rescored())
            e.what += fmt::format(" (of {}, its returns re-scored for alpha {} beta {})", gait_dir_,
                                  cfg_.env().fish().alpha(), cfg_.env().fish().beta());
          e.ret = best.ret;
          e.metrics = {{"ct", best.ct}, {"cl", best.cl}, {"cp", best.cp}, {"eta", best.eta}, {"st", best.st}};
          e.steps = best.steps;
          e.early_stop = best.early_stop;
          if (again && again->failed.empty()) {
            e.metrics = again->metrics;
            // A re-scored return against the one the workers computed in this env: the same episode, so
            // they differ by the float rounding of the re-weighed terms only (~1e-7 of them).
            if (rescored())
              spdlog::info("pipeline: {}: re-scored return {:.6f}, run again in this env {:.6f}", label,
                           best.ret, again->ret);
          }
          return e;
        };
        if (!top.empty()) results_.insert(results_.begin(), gait_row(kBestGait, top.front(), gait_again_));
        results_.insert(results_.begin() + (top.empty() ? 0 : 1), equal_budget_result(top, gait_row));
      } catch (const std::exception& e) {
        spdlog::error("pipeline: cannot read the gait search's results: {}", e.what());
      }
    }
    try {
      std::vector<EvalResult> all = results_;
      all.insert(all.end(), refined_.begin(), refined_.end());
      const std::string md = write_run_summary(run_dir_, cfg_, all, times_);
      spdlog::info("pipeline: done; summary in {}", md);
      for (auto& r : results_)
        if (r.failed.empty())
          spdlog::info("pipeline: {:<15} return {:10.2f}  C_T {:8.4f}  eta {:8.4f}", r.label, r.ret,
                       r.metrics.count("ct") ? r.metrics.at("ct") : 0.0,
                       r.metrics.count("eta") ? r.metrics.at("eta") : 0.0);
        else
          spdlog::warn("pipeline: {:<15} {}", r.label, r.failed);
    } catch (const std::exception& e) {
      spdlog::error("pipeline: {}", e.what());
    }
  }

  RunConfig cfg_;
  std::string run_dir_, gait_dir_;
  std::optional<SearchForPreference> search_;  // gait_dir_'s rows for this preference, once read
  std::vector<Stage> stages_;
  size_t next_ = 0;
  std::unique_ptr<Job> stage_;
  double stage_start_s_ = 0;
  std::vector<EvalResult> results_, ppo_evals_, refined_;
  std::optional<EvalResult> gait_again_, equal_again_;  // the two best gaits again on the training grid
  std::string last_ckpt_;
  std::vector<StageTime> times_;
  bool finished_ = false;
};

}  // namespace

std::unique_ptr<Job> make_pipeline_job(const RunConfig& cfg, const std::string& run_dir, bool resume) {
  return std::make_unique<PipelineJob>(cfg, run_dir, resume);
}

}  // namespace fishrl
