#include "gaits_job.h"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string_view>

#include "config_load.h"
#include "env_compare.h"
#include "episode_specs.h"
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

class GaitsJob final : public Job {
 public:
  GaitsJob(const RunConfig& cfg, const std::string& run_dir)
      : cfg_(cfg),
        search_(cfg.job().gait_search()),
        list_(gait_list(search_)),
        gaits_(list_.gaits),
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
                 GaitSearch::Method_Name(search_.method()), resumed_, csv_path_, pending_.size());
  }

  std::string name() const override { return "gaits"; }

  void poll(LeaseTable& table, double now_s) override {
    if (start_s_ < 0) start_s_ = last_pareto_s_ = now_s;
    while (next_ < pending_.size() && table.queued() < kQueueAhead) {
      const Gait& g = gaits_[pending_[next_++]];
      const uint64_t seed = episode_seed(SeedStream::kGait, cfg_.seed(), g.index);
      gait_of_episode_[table.add_episode(episode_spec(cfg_, gait_policy(g.to_proto()), seed, "gait"))] =
          pending_[next_ - 1];
    }
    if (dirty_ && now_s - last_pareto_s_ >= search_.pareto_every_s()) {
      write_pareto();
      last_pareto_s_ = now_s;
    }
  }

  void on_episode(CompletedEpisode&& ep) override {
    const auto it = gait_of_episode_.find(ep.spec.episode_id());
    if (it == gait_of_episode_.end()) {
      spdlog::warn("gait search: episode {} is not one of this search's; ignored", ep.spec.episode_id());
      return;
    }
    const size_t pos = it->second;
    gait_of_episode_.erase(it);
    const auto& s = ep.summary;
    auto metric = [&](const char* k) {
      auto m = s.metrics().find(k);
      return m == s.metrics().end() ? std::numeric_limits<double>::quiet_NaN() : m->second;
    };
    GaitResult r;
    r.gait = gaits_[pos];
    r.ct = metric("ct");
    r.cl = metric("cl");
    r.cp = metric("cp");
    r.eta = metric("eta");
    // One omega for every DOF: the period is 2 pi / omega and St = L*/(T U) = omega / 2 pi in our units;
    // the env's own measurement (of the motion's dominant period) wins when it reports one.
    r.st = s.metrics().count("st") ? metric("st") : r.gait.omega / (2 * std::numbers::pi);
    r.ret = s.episode_return();
    r.steps = s.steps();
    r.early_stop = s.early_stop();
    r.episode_id = s.episode_id();
    add(pos, std::move(r));
  }

  // A gait whose episode fails every attempt is a result of the search too (it cannot run in this env), so
  // it gets its row, with NaN coefficients and the reason as its early stop, instead of being waited for.
  // The row keeps a resumed search from running it again; deleting the row does.
  void on_abandoned(const wire::EpisodeSpec& spec, const std::string& reason) override {
    const auto it = gait_of_episode_.find(spec.episode_id());
    if (it == gait_of_episode_.end()) return;
    GaitResult r;
    const size_t pos = it->second;
    r.gait = gaits_[pos];
    gait_of_episode_.erase(it);
    r.ct = r.cl = r.cp = r.eta = r.st = r.ret = std::numeric_limits<double>::quiet_NaN();
    r.early_stop = std::string(kAbandoned) + reason;
    r.episode_id = spec.episode_id();
    spdlog::warn("gait search: gait {} recorded as failed in {} ({}); delete its row there to run it again",
                 r.gait.index, csv_path_, r.early_stop);
    add(pos, std::move(r));
  }

  bool done() const override { return resumed_ + done_now_ >= gaits_.size(); }

  JobProgress progress(double now_s) const override {
    const uint64_t done = resumed_ + done_now_, total = gaits_.size();
    const double el = start_s_ < 0 ? 0 : now_s - start_s_;
    return {name(), total ? double(done) / double(total) : 1.0,
            done >= total ? 0.0
            : done_now_   ? el / double(done_now_) * double(total - done)
                          : -1.0};
  }

  std::string status(double now_s) const override {
    const uint64_t done = resumed_ + done_now_, total = gaits_.size();
    const double el = start_s_ < 0 ? 0 : now_s - start_s_;
    // Remaining time at this session's rate (resumed gaits took no time here); unknown before the first.
    const std::string eta = done >= total ? std::string("0s")
                            : done_now_
                                ? fmt::format("{:.0f}s", el / double(done_now_) * double(total - done))
                                : std::string("?");
    return fmt::format("gaits {}/{} ({} resumed) best C_T {} best eta {} early stops {}{} ETA {}", done,
                       total, resumed_, best_text(best_ct_, &GaitResult::ct),
                       best_text(best_eta_, &GaitResult::eta), early_stops_, abandoned_note(abandoned_), eta);
  }

  void on_shutdown() override {
    write_pareto();
    if (done())
      spdlog::info(
          "gait search done: {} gaits ({} duplicates skipped), best C_T {}, best eta {}, {} early stops, {} "
          "abandoned, Pareto front {} gaits in {}",
          gaits_.size(), list_.duplicates(), best_text(best_ct_, &GaitResult::ct),
          best_text(best_eta_, &GaitResult::eta), early_stops_, abandoned_, front_size_, pareto_path_);
  }

 private:
  void resume(const std::string& run_dir) {
    GaitsCsv csv = read_gaits_csv(csv_path_);
    if (csv.torn_tail) {
      spdlog::warn("{}: the last line was cut off (a crash while writing it); that gait runs again",
                   csv_path_);
      fs::resize_file(csv_path_, csv.complete_bytes);  // appending must start on a fresh line
    }
    const auto matched = match_results(csv, list_, csv_path_);
    const auto& done = matched.done;
    size_t n_done = matched.repeat_rows;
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
    for (size_t i = 0; i < gaits_.size(); ++i) {
      if (done[i]) {
        GaitResult r = *done[i];
        r.gait = gaits_[i];  // canonical, also for a row written before canonical forms
        record(i, std::move(r));
        ++resumed_;
      } else {
        pending_.push_back(i);
      }
    }
    dirty_ = true;  // the front of what was read, even if nothing new arrives
  }

  void add(size_t pos, GaitResult r) {
    csv_ << gaits_csv_row(r) << '\n' << std::flush;
    if (!csv_) throw std::runtime_error("cannot write " + csv_path_ + ": check the disk of the run dir");
    record(pos, std::move(r));
    ++done_now_;
  }

  // i: the gait's position in gaits_ (its index may be larger: skipped repeats leave gaps).
  void record(size_t i, GaitResult r) {
    if (r.early_stop.starts_with(kAbandoned))
      ++abandoned_;
    else if (!r.early_stop.empty())
      ++early_stops_;
    results_[i] = std::move(r);
    const GaitResult& g = *results_[i];
    const auto p = g.performance();
    if (p.usable && std::isfinite(p.ct) && (!best_ct_ || p.ct > results_[*best_ct_]->ct)) best_ct_ = i;
    if (p.usable && p.ct > 0 && std::isfinite(p.eta) && (!best_eta_ || p.eta > results_[*best_eta_]->eta))
      best_eta_ = i;
    dirty_ = true;
  }

  std::string best_text(const std::optional<size_t>& i, double GaitResult::*field) const {
    return i ? fmt::format("{:.4g} (gait {})", (*results_[*i]).*field, gaits_[*i].index) : std::string("-");
  }

  void write_pareto() {
    std::vector<const GaitResult*> rows;
    std::vector<GaitPerformance> perf;
    for (const auto& r : results_)
      if (r) rows.push_back(&*r), perf.push_back(r->performance());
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
  std::string csv_path_, pareto_path_;
  std::ofstream csv_;
  std::vector<std::optional<GaitResult>> results_;  // by position in gaits_
  std::vector<size_t> pending_;                     // positions of the gaits not in gaits.csv, in order
  size_t next_ = 0;                                 // pending_[next_] is the next gait to lease
  std::map<uint64_t, size_t> gait_of_episode_;      // episode id -> position in gaits_, for leased gaits
  uint64_t resumed_ = 0, done_now_ = 0, early_stops_ = 0, abandoned_ = 0;
  size_t front_size_ = 0;
  std::optional<size_t> best_ct_, best_eta_;  // positions in gaits_
  double start_s_ = -1, last_pareto_s_ = 0;
  bool dirty_ = false;
};

}  // namespace

std::unique_ptr<Job> make_gaits_job(const RunConfig& cfg, const std::string& run_dir) {
  return std::make_unique<GaitsJob>(cfg, run_dir);
}

}  // namespace fishrl
