#include "gaits_job.h"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <string_view>

#include "config_load.h"
#include "env_compare.h"
#include "episode_specs.h"
#include "gait_optimiser.h"
#include "gait_sampler.h"
#include "gaits_csv.h"
#include "pareto.h"

namespace fishrl {
namespace {

namespace fs = std::filesystem;

// Gaits waiting in the lease table at a time: enough to keep any number of idle workers busy between two
// polls, few enough that a million-gait search does not sit in memory as episode specs.
constexpr size_t kQueueAhead = 256;

// The early_stop of a gait whose episode was abandoned (gaits.csv keeps it like an early stop).
constexpr std::string_view kAbandoned = "abandoned: ";

// Results already in gaits.csv were run with the env of RUN_DIR/config.pbtxt (the daemon writes it at every
// start); mixing them with gaits run in another env (resolution, Re, alpha/beta...) would make one front of
// incomparable numbers. Returns what differs, empty if nothing (or no earlier config to compare with).
std::string env_difference(const RunConfig& cfg, const std::string& run_dir) {
  const std::string path = run_dir + "/config.pbtxt";
  if (!fs::exists(path)) return "";
  RunConfig before;
  try {
    before = load_config_file(path);
  } catch (const std::exception& e) {
    spdlog::warn("cannot compare the env with the earlier run's {} ({}); assuming it is the same", path,
                 e.what());
    return "";
  }
  return env_difference(before.env(), cfg.env());
}

// A finished gait episode as its gaits.csv row; the caller sets the gait and the stage.
GaitResult result_of(const wire::EpisodeSummary& s, const Gait& g) {
  auto metric = [&](const char* k) {
    auto m = s.metrics().find(k);
    return m == s.metrics().end() ? std::numeric_limits<double>::quiet_NaN() : m->second;
  };
  GaitResult r;
  r.gait = g;
  r.ct = metric("ct");
  r.cl = metric("cl");
  r.cp = metric("cp");
  r.eta = metric("eta");
  // One omega for every DOF: the period is 2 pi / omega and St = L*/(T U) = omega / 2 pi in our units;
  // the env's own measurement (of the motion's dominant period) wins when it reports one.
  r.st = s.metrics().count("st") ? metric("st") : g.omega / (2 * std::numbers::pi);
  r.ret = s.episode_return();
  r.steps = s.steps();
  r.early_stop = s.early_stop();
  r.episode_id = s.episode_id();
  return r;
}

// The row of a gait whose episode failed every attempt: NaN coefficients, the reason as its early stop.
GaitResult abandoned_result(const Gait& g, uint64_t episode_id, const std::string& reason) {
  GaitResult r;
  r.gait = g;
  r.ct = r.cl = r.cp = r.eta = r.st = r.ret = std::numeric_limits<double>::quiet_NaN();
  r.early_stop = std::string(kAbandoned) + reason;
  r.episode_id = episode_id;
  return r;
}

// The best value of a field so far and the gait that has it.
struct Best {
  double value = 0;
  uint64_t gait = 0;
};

class GaitsJob final : public Job {
 public:
  GaitsJob(const RunConfig& cfg, const std::string& run_dir)
      : cfg_(cfg),
        search_(cfg.job().gait_search()),
        list_(gait_list(search_)),
        gaits_(list_.gaits),
        first_tag_(first_stage_tag(search_.method())),
        csv_path_(run_dir + "/gaits.csv"),
        pareto_path_(run_dir + "/pareto.csv"),
        results_(gaits_.size()) {
    fs::create_directories(run_dir);
    resume(run_dir);
    csv_.open(csv_path_, std::ios::app);
    if (!csv_) throw std::runtime_error("cannot open " + csv_path_ + " for appending");
    if (fs::file_size(csv_path_) == 0) csv_ << kGaitsCsvHeader << '\n' << std::flush;
    spdlog::info(
        "gait search: {} gaits listed, {} duplicates skipped (a phase on a zero amplitude, or a repeated "
        "point)",
        list_.listed, list_.duplicates());
    spdlog::info("gait search: {} distinct gaits ({}), {} done in {}, {} to run", gaits_.size(),
                 GaitSearch::Method_Name(search_.method()), resumed_first_, csv_path_, pending_.size());
    if (has_optimiser(search_))
      spdlog::info("gait search: then the optimiser (CMA-ES), {} episodes: {} done in {}",
                   search_.optimiser().budget(), resumed_ - resumed_first_, csv_path_);
  }

  std::string name() const override { return "gaits"; }

  void poll(LeaseTable& table, double now_s) override {
    if (start_s_ < 0) start_s_ = last_pareto_s_ = now_s;
    while (next_ < pending_.size() && table.queued() < kQueueAhead) {
      const Gait& g = gaits_[pending_[next_++]];
      gait_of_episode_[table.add_episode(gait_spec(g))] = pending_[next_ - 1];
    }
    // The optimiser's current generation, all at once: lambda episodes in parallel on the workers. Between
    // generations (the last results of one are needed to ask the next) the idle workers wait.
    if (opt_ && !opt_->done())
      for (size_t slot = 0; slot < opt_->candidates().size(); ++slot)
        if (!opt_->has_result(slot) && leased_slots_.insert(slot).second)
          opt_of_episode_[table.add_episode(gait_spec(opt_->candidates()[slot]))] = {opt_->generation(),
                                                                                     slot};
    if (dirty_ && now_s - last_pareto_s_ >= search_.pareto_every_s()) {
      write_pareto();
      last_pareto_s_ = now_s;
    }
  }

  void on_episode(CompletedEpisode&& ep) override {
    const uint64_t id = ep.spec.episode_id();
    if (const auto it = gait_of_episode_.find(id); it != gait_of_episode_.end()) {
      const size_t pos = it->second;
      gait_of_episode_.erase(it);
      add(pos, result_of(ep.summary, gaits_[pos]));
    } else if (const auto o = opt_of_episode_.find(id); o != opt_of_episode_.end()) {
      const auto [generation, slot] = o->second;
      opt_of_episode_.erase(o);
      if (generation == opt_->generation())
        add_optimised(slot, result_of(ep.summary, opt_->candidates()[slot]));
      else  // cannot happen: a generation ends only when every one of its episodes is in
        spdlog::warn("gait search: episode {} of optimiser generation {} arrived in generation {}; ignored",
                     id, generation, opt_->generation());
    } else {
      spdlog::warn("gait search: episode {} is not one of this search's; ignored", id);
    }
  }

  // A gait whose episode fails every attempt is a result of the search too (it cannot run in this env), so
  // it gets its row, with NaN coefficients and the reason as its early stop, instead of being waited for.
  // The row keeps a resumed search from running it again; deleting the row does (a first-stage gait; an
  // optimiser's row is part of its generation: delete that and every later generation).
  void on_abandoned(const wire::EpisodeSpec& spec, const std::string& reason) override {
    std::optional<GaitResult> r;
    if (const auto it = gait_of_episode_.find(spec.episode_id()); it != gait_of_episode_.end()) {
      const size_t pos = it->second;
      gait_of_episode_.erase(it);
      r = abandoned_result(gaits_[pos], spec.episode_id(), reason);
      warn_abandoned(*r);
      add(pos, std::move(*r));
    } else if (const auto o = opt_of_episode_.find(spec.episode_id()); o != opt_of_episode_.end()) {
      const auto [generation, slot] = o->second;
      opt_of_episode_.erase(o);
      if (generation != opt_->generation()) return;
      r = abandoned_result(opt_->candidates()[slot], spec.episode_id(), reason);
      warn_abandoned(*r);
      add_optimised(slot, std::move(*r));
    }
  }

  bool done() const override { return first_stage_done() && (!opt_ || opt_->done()); }

  JobProgress progress(double now_s) const override {
    const uint64_t done = resumed_ + done_now_, total = total_episodes();
    const double el = start_s_ < 0 ? 0 : now_s - start_s_;
    if (this->done()) return {name(), 1.0, 0.0};
    return {name(), total ? double(done) / double(total) : 1.0,
            done_now_ ? el / double(done_now_) * double(total - std::min(done, total)) : -1.0};
  }

  std::string status(double now_s) const override {
    const uint64_t done = resumed_ + done_now_, total = total_episodes();
    const double el = start_s_ < 0 ? 0 : now_s - start_s_;
    // Remaining time at this session's rate (resumed gaits took no time here); unknown before the first.
    const std::string eta =
        this->done() ? std::string("0s")
        : done_now_  ? fmt::format("{:.0f}s", el / double(done_now_) * double(total - std::min(done, total)))
                     : std::string("?");
    std::string optimiser;
    if (opt_)
      optimiser = fmt::format(" optimiser {} best return {}", opt_->done() ? "done" : opt_->stage(),
                              best_text(best_return_));
    return fmt::format("gaits {}/{} ({} resumed) best C_T {} best eta {} early stops {}{}{} ETA {}", done,
                       total, resumed_, best_text(best_ct_), best_text(best_eta_), early_stops_,
                       abandoned_note(abandoned_), optimiser, eta);
  }

  void on_shutdown() override {
    write_pareto();
    if (!done()) return;
    spdlog::info(
        "gait search done: {} gaits ({} duplicates skipped), best C_T {}, best eta {}, {} early stops, {} "
        "abandoned, Pareto front {} gaits in {}",
        gaits_.size() + opt_results_.size(), list_.duplicates(), best_text(best_ct_), best_text(best_eta_),
        early_stops_, abandoned_, front_size_, pareto_path_);
    if (opt_)
      spdlog::info(
          "gait search: the optimiser ran {} of its {} episodes in {} generations{}: best return {} (the "
          "first stage's {} gaits: {})",
          opt_->evaluations(), opt_->budget(), opt_->generation(),
          opt_->stop_reason() == CmaesStop::kNone
              ? ""
              : fmt::format(" (stopped: {})", cmaes_stop_name(opt_->stop_reason())),
          best_text(best_return_), gaits_.size(), best_text(best_return_first_));
  }

 private:
  wire::EpisodeSpec gait_spec(const Gait& g) const {
    const uint64_t seed = episode_seed(SeedStream::kGait, cfg_.seed(), g.index);
    return episode_spec(cfg_, gait_policy(g.to_proto()), seed, "gait");
  }

  bool first_stage_done() const { return resumed_first_ + done_first_ >= gaits_.size(); }
  uint64_t total_episodes() const {
    return gaits_.size() + (has_optimiser(search_) ? search_.optimiser().budget() : 0);
  }

  void resume(const std::string& run_dir) {
    GaitsCsv csv = read_gaits_csv(csv_path_);
    if (csv.torn_tail) {
      spdlog::warn("{}: the last line was cut off (a crash while writing it); that gait runs again",
                   csv_path_);
      fs::resize_file(csv_path_, csv.complete_bytes);  // appending must start on a fresh line
    }
    std::vector<const GaitResult*> optimised;
    for (const auto& r : csv.rows)
      if (r.from_optimiser()) optimised.push_back(&r);
    const auto matched = match_results(csv, list_, csv_path_);
    const auto& done = matched.done;
    size_t n_done = matched.repeat_rows + optimised.size();
    for (const auto* r : done) n_done += r != nullptr;
    if (n_done > 0) {
      const std::string diff = env_difference(cfg_, run_dir);
      if (!diff.empty())
        throw GaitsCsvError(
            csv_path_ + " holds " + std::to_string(n_done) +
            " gaits run with another env than this config's (earlier " + run_dir +
            "/config.pbtxt vs now):\n" + diff +
            "their C_T and eta would not compare with new ones. Use a new --run-dir, or the env "
            "of that run");
    }
    if (matched.repeat_rows)
      spdlog::info("{}: {} rows are of gaits this search now skips as repeats of another; not used",
                   csv_path_, matched.repeat_rows);
    if (csv.v1) {
      // A file from before the stage column: every row is the first stage's. Rewritten whole (temp file,
      // then rename) with the column, so that the rows appended now fit its header.
      std::vector<const GaitResult*> rows;
      for (auto& r : csv.rows) r.stage = first_tag_, rows.push_back(&r);
      write_gaits_file(csv_path_, rows);
      spdlog::info("{}: written again with the stage column ({} rows, stage {})", csv_path_, rows.size(),
                   first_tag_);
    }
    for (size_t i = 0; i < gaits_.size(); ++i) {
      if (done[i]) {
        GaitResult r = *done[i];
        r.gait = gaits_[i];  // canonical, also for a row written before canonical forms
        record_first(i, std::move(r));
        ++resumed_first_;
      } else {
        pending_.push_back(i);
      }
    }
    resumed_ = resumed_first_;
    if (!optimised.empty() && !has_optimiser(search_))
      throw GaitsCsvError(fmt::format(
          "{}:{}: {} rows of the optimiser (stage 'cmaes ...') but job.gait_search has no "
          "optimiser (or budget 0): use a new --run-dir, give the optimiser back, or delete those "
          "rows",
          csv_path_, optimised.front()->line, optimised.size()));
    if (!optimised.empty() && !first_stage_done())
      throw GaitsCsvError(fmt::format(
          "{}:{}: {} rows of the optimiser, but {} gaits of the first stage are not in the file (a larger "
          "samples, another grid?): the optimiser starts from the first stage's best gait, so its rows would "
          "not be the ones it asks for. Use a new --run-dir, or delete the rows of stage 'cmaes ...'",
          csv_path_, optimised.front()->line, optimised.size(), pending_.size()));
    if (first_stage_done()) start_optimiser(optimised);
    dirty_ = true;  // the front of what was read, even if nothing new arrives
  }

  // The second stage, once every first-stage gait has its result: from the best of them by return, the
  // rows of an earlier run's optimiser told again (gait_optimiser.h).
  void start_optimiser(const std::vector<const GaitResult*>& earlier = {}) {
    if (!has_optimiser(search_) || opt_ || no_start_) return;
    std::vector<const GaitResult*> first;
    for (const auto& r : results_) first.push_back(r ? &*r : nullptr);
    const GaitResult* start = optimiser_start(first);
    if (!start) {
      spdlog::warn(
          "gait search: no gait of the first stage ran to its time limit: the optimiser has nowhere to start "
          "and does not run");
      no_start_ = true;
      return;
    }
    opt_ = std::make_unique<GaitOptimiser>(search_, list_.listed, start->gait);
    const size_t told = opt_->replay(earlier, csv_path_);
    for (const auto* r : earlier) record(opt_results_.emplace_back(*r));
    resumed_ += told;
    const uint32_t b = opt_->budget(), lam = uint32_t(opt_->lambda());
    spdlog::info(
        "gait search: the optimiser (CMA-ES, lambda {}, sigma0 {}, seed {}) over the {} free parameters ({}) "
        "from gait {} (return {:.6g}): {} episodes, {} generations{}, gaits {} on{}",
        lam, search_.optimiser().sigma0(), search_.optimiser().seed(), opt_->dimension(), opt_->free_names(),
        start->gait.index, start->ret, b, b / lam, b % lam ? fmt::format(" and {} candidates", b % lam) : "",
        list_.listed, told ? fmt::format("; {} resumed (now {})", told, opt_->stage()) : "");
  }

  void add(size_t pos, GaitResult r) {
    r.stage = first_tag_;
    write_row(r);
    record_first(pos, std::move(r));
    ++done_now_;
    ++done_first_;
    if (first_stage_done()) start_optimiser();
  }

  void add_optimised(size_t slot, GaitResult r) {
    r.stage = opt_->stage();
    write_row(r);
    const GaitResult& kept = opt_results_.emplace_back(std::move(r));
    record(kept);
    ++done_now_;
    const uint32_t generation = opt_->generation();
    if (!opt_->add(slot, kept)) return;
    leased_slots_.clear();  // every slot of that generation has its result
    spdlog::info(
        "gait search: optimiser generation {} in ({} of {} episodes): best return {}, sigma {:.4g}{}",
        generation, opt_->evaluations(), opt_->budget(), best_text(best_return_), opt_->cmaes().sigma(),
        opt_->stop_reason() == CmaesStop::kNone
            ? ""
            : fmt::format("; CMA-ES stopped ({}): the rest of the budget is not run",
                          cmaes_stop_name(opt_->stop_reason())));
  }

  void write_row(const GaitResult& r) {
    csv_ << gaits_csv_row(r) << '\n' << std::flush;
    if (!csv_) throw std::runtime_error("cannot write " + csv_path_ + ": check the disk of the run dir");
  }

  void warn_abandoned(const GaitResult& r) const {
    spdlog::warn("gait search: gait {} recorded as failed in {} ({}); delete its row there to run it again",
                 r.gait.index, csv_path_, r.early_stop);
  }

  // i: the gait's position in gaits_ (its index may be larger: skipped repeats leave gaps).
  void record_first(size_t i, GaitResult r) {
    results_[i] = std::move(r);
    record(*results_[i]);
    const auto p = results_[i]->performance();
    if (p.usable && std::isfinite(p.ret) && (!best_return_first_ || p.ret > best_return_first_->value))
      best_return_first_ = Best{p.ret, results_[i]->gait.index};
  }

  void record(const GaitResult& g) {
    if (g.early_stop.starts_with(kAbandoned))
      ++abandoned_;
    else if (!g.early_stop.empty())
      ++early_stops_;
    const auto p = g.performance();
    const uint64_t i = g.gait.index;
    if (p.usable && std::isfinite(p.ct) && (!best_ct_ || p.ct > best_ct_->value)) best_ct_ = Best{p.ct, i};
    if (p.usable && p.ct > 0 && std::isfinite(p.eta) && (!best_eta_ || p.eta > best_eta_->value))
      best_eta_ = Best{p.eta, i};
    if (p.usable && std::isfinite(p.ret) && (!best_return_ || p.ret > best_return_->value))
      best_return_ = Best{p.ret, i};
    dirty_ = true;
  }

  static std::string best_text(const std::optional<Best>& b) {
    return b ? fmt::format("{:.4g} (gait {})", b->value, b->gait) : std::string("-");
  }

  // Every gait run, the optimiser's too: the front of what the search found.
  void write_pareto() {
    std::vector<const GaitResult*> rows;
    std::vector<GaitPerformance> perf;
    for (const auto& r : results_)
      if (r) rows.push_back(&*r), perf.push_back(r->performance());
    for (const auto& r : opt_results_) rows.push_back(&r), perf.push_back(r.performance());
    std::vector<const GaitResult*> front;
    for (size_t k : pareto_front(perf)) front.push_back(rows[k]);
    write_gaits_file(pareto_path_, front);
    front_size_ = front.size();
    dirty_ = false;
  }

  RunConfig cfg_;
  GaitSearch search_;
  GaitList list_;
  const std::vector<Gait>& gaits_;  // list_.gaits: distinct, canonical; positions index the members below
  std::string first_tag_;           // the first stage's rows' stage column: "grid", "sobol", "halton"
  std::string csv_path_, pareto_path_;
  std::ofstream csv_;
  std::vector<std::optional<GaitResult>> results_;  // by position in gaits_
  std::vector<size_t> pending_;                     // positions of the gaits not in gaits.csv, in order
  size_t next_ = 0;                                 // pending_[next_] is the next gait to lease
  std::map<uint64_t, size_t> gait_of_episode_;      // episode id -> position in gaits_, for leased gaits
  // The optimiser: made when the first stage is done (none if the search has none, or no gait to start from).
  std::unique_ptr<GaitOptimiser> opt_;
  bool no_start_ = false;
  std::deque<GaitResult> opt_results_;  // its results in the order they came (stable references)
  std::map<uint64_t, std::pair<uint32_t, size_t>> opt_of_episode_;  // episode id -> (generation, slot)
  std::set<size_t> leased_slots_;                                   // of the current generation
  uint64_t resumed_first_ = 0, done_first_ = 0;  // the first stage's gaits from gaits.csv, and run now
  uint64_t resumed_ = 0, done_now_ = 0;          // every gait's, the optimiser's too
  uint64_t early_stops_ = 0, abandoned_ = 0;
  size_t front_size_ = 0;
  std::optional<Best> best_ct_, best_eta_, best_return_, best_return_first_;
  double start_s_ = -1, last_pareto_s_ = 0;
  bool dirty_ = false;
};

}  // namespace

std::unique_ptr<Job> make_gaits_job(const RunConfig& cfg, const std::string& run_dir) {
  return std::make_unique<GaitsJob>(cfg, run_dir);
}

}  // namespace fishrl
