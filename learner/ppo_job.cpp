#include "ppo_job.h"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <deque>
#include <filesystem>
#include <future>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <thread>

#include "checkpoint.h"
#include "config_load.h"
#include "episode_specs.h"
#include "learner_options.h"
#include "policy_runtime.h"
#include "ppo_learner.h"
#include "progress_csv.h"
#include "tensorboard_writer.h"
#include "trajectory_convert.h"
#include "wire_weights.h"

namespace fishrl {
namespace {

namespace fs = std::filesystem;

int learner_threads(const RunConfig& cfg) {
  if (cfg.learner().threads()) return int(cfg.learner().threads());
  // Leave a core for the ZeroMQ I/O and the daemon loop.
  return std::max(1, int(std::thread::hardware_concurrency()) - 1);
}

// Abandoned PPO episodes are replaced by new ones; this many in a row with none accepted between says every
// episode of the config fails (not one seed's), and replacing them would go on forever.
constexpr uint64_t kAbandonedInARow = 10;

// The seed index of slot `slot` of round `round`: a function of the two alone, so a resumed run draws the
// seeds the uninterrupted one drew. A round has far fewer than 7919 slots.
uint64_t seed_index(uint64_t round, uint64_t slot) { return 7919ull * round + slot; }

// The training curve's window: the mean return of the last 20 episodes, in round order.
constexpr size_t kReturnWindow = 20;

std::string encode_doubles(const std::deque<double>& v) {
  std::string s;
  char buf[40];
  for (double x : v) s += std::string(buf, size_t(std::snprintf(buf, sizeof buf, "%.17g ", x)));
  return s;
}
std::deque<double> decode_doubles(const std::string& s) {
  std::deque<double> v;
  std::istringstream in(s);
  for (double x; in >> x;) v.push_back(x);
  return v;
}

// One round: the episodes update `index` trains on, all acted by weights `version`, in slot order.
struct Round {
  uint64_t index = 0, version = 0;
  std::vector<std::optional<ppo::Trajectory>> slots;
  std::vector<wire::EpisodeSummary> summaries;  // of the accepted slots, for the curves
  std::map<uint64_t, size_t> slot_of;           // episode id -> slot
  uint64_t frames = 0;
  size_t outstanding = 0, accepted = 0;
};

class PpoJob final : public Job {
 public:
  PpoJob(const RunConfig& cfg, const PpoJobOptions& opt) : cfg_(cfg), opt_(opt) {
    policy::set_torch_threads(learner_threads(cfg), 1);
    L_ = std::make_unique<ppo::PpoLearner>(learner_options(cfg));
    std::map<std::string, std::string> extras;
    if (opt.resume) {
      extras = L_->load_checkpoint(opt.run_dir);
      if (auto it = extras.find("config_hash"); it != extras.end() && it->second != config_hash(cfg))
        spdlog::warn("resuming with a config that differs from the checkpoint's (hash {} vs {})",
                     config_hash(cfg), it->second);
      if (auto it = extras.find("episodes"); it != extras.end()) episodes_ = std::stoull(it->second);
      if (auto it = extras.find("returns"); it != extras.end()) returns_ = decode_doubles(it->second);
      auto c = L_->counters();
      spdlog::info("resumed from {}: iteration {}, {} steps, weights version {}", opt.run_dir, c.iteration,
                   c.global_step, c.version);
      done_ = c.global_step >= cfg.job().total_steps();  // killed after its last update: nothing left
      if (done_) spdlog::info("PPO had reached job.total_steps {} before: done", cfg.job().total_steps());
    } else if (!opt.init_checkpoint.empty() || !cfg.job().init_checkpoint().empty()) {
      const std::string init =
          opt.init_checkpoint.empty() ? cfg.job().init_checkpoint() : opt.init_checkpoint;
      L_->load_checkpoint(init);
      spdlog::info("PPO starts from the weights in {}", init);
    }
    const auto c = L_->counters();
    trained_ = c.iteration;
    next_round_ = trained_;
    fs::create_directories(opt.run_dir);
    // The rows after the checkpoint were made by updates the resumed run makes again.
    if (opt.resume)
      if (size_t n =
              ppo::drop_rows_after(opt.run_dir + "/progress.csv", "charts/iteration", double(trained_)))
        spdlog::info("progress.csv: {} rows after iteration {} dropped; the resumed run writes them again", n,
                     trained_);
    csv_ = std::make_unique<ppo::ProgressCsv>(opt.run_dir + "/progress.csv");
    tb_ = std::make_unique<ppo::TensorboardWriter>(opt.run_dir + "/tb");
    restore_lagged_weights(extras);
    publish(trained_, c.global_step);
  }

  std::string name() const override { return "ppo"; }

  void poll(LeaseTable& table, double now_s) override {
    if (start_s_ < 0) start_s_ = now_s, start_steps_ = L_->counters().global_step;
    if (training_.valid() && training_.wait_for(std::chrono::seconds(0)) == std::future_status::ready)
      finish_update(training_.get(), now_s);
    if (!done_) open_rounds();
    for (auto& r : rounds_) fill(r, table);
    if (!done_ && !training_.valid() && !rounds_.empty() && complete(rounds_.front())) start_training();
  }

  void on_episode(CompletedEpisode&& ep) override {
    Round* r = round_of(ep.spec.episode_id());
    if (!r) return;  // not this job's (or of a round a resume dropped)
    const size_t slot = r->slot_of.at(ep.spec.episode_id());
    --r->outstanding;
    ++r->accepted;
    abandoned_in_a_row_ = 0;
    ppo::Trajectory t = to_trajectory(ep.spec, ep.chunks);
    r->frames += t.size();
    r->slots[slot] = std::move(t);
    if (r->summaries.size() < r->slots.size()) r->summaries.resize(r->slots.size());
    r->summaries[slot] = ep.summary;
  }

  // A round needs frames, not that episode: poll queues another slot in its place (a fresh seed, the round's
  // weights). An abandoned episode is a failure the same run need not repeat, so it is not reproducible.
  void on_abandoned(const wire::EpisodeSpec& spec, const std::string& reason) override {
    Round* r = round_of(spec.episode_id());
    if (!r) return;
    spdlog::info("PPO: episode {} (round {}) abandoned; another episode takes its place", spec.episode_id(),
                 r->index);
    --r->outstanding;
    ++abandoned_;
    ++abandoned_in_a_row_;
    last_abandoned_ = reason;
  }

  // A lagged run's last round may be open when the last update ends: it runs to the end untrained, so the
  // episodes.csv of every re-run holds the same episodes, not those that happened to arrive in time.
  bool done() const override {
    if (!done_ || training_.valid()) return false;
    for (auto& r : rounds_)
      if (!complete(r)) return false;
    return true;
  }

  std::string failure() const override {
    if (abandoned_in_a_row_ < kAbandonedInARow) return {};
    return fmt::format(
        "{} episodes abandoned in a row, none accepted (last: {}): the env or policy of this "
        "config fails every episode",
        abandoned_in_a_row_, last_abandoned_);
  }

  const wire::Weights* weights(uint64_t version) const override {
    for (auto& w : published_)
      if (w.version() == version) return &w;
    return nullptr;
  }
  uint64_t latest_weights_version() const override {
    return published_.empty() ? 0 : published_.back().version();
  }

  JobProgress progress(double now_s) const override {
    const auto c = L_->counters();
    const double el = start_s_ < 0 ? 0 : now_s - start_s_;
    const double sps = el > 0 ? double(c.global_step + collected() - start_steps_) / el : 0;
    const double total = double(cfg_.job().total_steps()), done = double(c.global_step + collected());
    return {name(), total > 0 ? std::min(1.0, done / total) : 1.0,
            sps > 0 ? std::max(0.0, total - done) / sps : -1.0};
  }

  std::string status(double now_s) const override {
    const auto c = L_->counters();
    const double el = start_s_ < 0 ? 0 : now_s - start_s_;
    const double sps = el > 0 ? double(c.global_step + collected() - start_steps_) / el : 0;
    const double left = double(cfg_.job().total_steps()) - double(c.global_step + collected());
    return fmt::format(
        "iter {} steps {}/{} episodes {}{} {:.0f} frames/s mean return(last {}) {:.1f} ETA {:.0f}s{}",
        c.iteration, c.global_step, cfg_.job().total_steps(), episodes_, abandoned_note(abandoned_), sps,
        returns_.size(), mean_return(), sps > 0 ? std::max(0.0, left) / sps : 0.0,
        training_.valid() ? " [training]" : "");
  }

  // A SIGTERM mid-run: the update in flight finishes and is saved, off the checkpoint schedule; it takes no
  // part in best.fishckpt and the next scheduled checkpoint removes it, so the kept set is the uninterrupted
  // run's.
  void on_shutdown() override {
    if (training_.valid()) finish_update(training_.get(), -1);
    if (trained_ != last_checkpoint_) checkpoint(false);
    tb_->flush();
  }

 private:
  uint64_t lag() const { return cfg_.learner().max_policy_lag(); }
  uint64_t max_steps() const { return cfg_.env().max_steps(); }

  // Frames accepted in rounds not yet trained (progress and ETA).
  uint64_t collected() const {
    uint64_t n = in_training_frames_;
    for (auto& r : rounds_) n += r.frames;
    return n;
  }

  double mean_return() const {
    return returns_.empty() ? 0 : std::accumulate(returns_.begin(), returns_.end(), 0.0) / returns_.size();
  }

  Round* round_of(uint64_t episode_id) {
    for (auto& r : rounds_)
      if (r.slot_of.count(episode_id)) return &r;
    return nullptr;
  }

  // Round k acts with the weights after update k - lag (the first round a run or a resume starts with acts
  // with the weights it has). It opens once those exist, if the updates before it leave steps to train:
  // judged from the steps after update k - lag, plus a round's minimum for each round in between, so the
  // decision does not depend on how far training has got meanwhile.
  void open_rounds() {
    while (true) {
      const uint64_t k = next_round_;
      // The update whose weights act round k; never before the earliest this process holds.
      const uint64_t source = std::max(k >= lag() ? k - lag() : 0, first_known_);
      auto it = version_after_.find(source);
      if (it == version_after_.end()) return;  // that update has not finished
      const uint64_t min_round = cfg_.ppo().episodes_per_update() ? 0 : cfg_.ppo().num_steps();
      if (steps_after_.at(source) + (k - source) * min_round >= cfg_.job().total_steps()) return;
      Round r;
      r.index = k, r.version = it->second;
      rounds_.push_back(std::move(r));
      ++next_round_;
    }
  }

  // Queues the round's next slots. episodes_per_update N: N accepted episodes. Otherwise ppo.num_steps
  // frames: a slot is queued while the accepted frames plus a full episode for each outstanding one fall
  // short, so the round is the shortest prefix of its slots that holds num_steps frames, whatever order they
  // arrive in.
  void fill(Round& r, LeaseTable& table) {
    const uint64_t per_update = cfg_.ppo().episodes_per_update();
    auto short_of = [&] {
      return per_update ? r.accepted + r.outstanding < per_update
                        : r.frames + r.outstanding * max_steps() < cfg_.ppo().num_steps();
    };
    while (short_of()) {
      const uint64_t slot = r.slots.size();
      const uint64_t id = table.add_episode(
          episode_spec(cfg_, network_policy(r.version + 1, false),  // wire versions are the learner's + 1
                       episode_seed(SeedStream::kTraining, cfg_.seed(), seed_index(r.index, slot)), "ppo"));
      r.slot_of[id] = slot;
      r.slots.emplace_back();
      ++r.outstanding;
    }
  }

  bool complete(const Round& r) const {
    if (r.outstanding) return false;
    const uint64_t per_update = cfg_.ppo().episodes_per_update();
    return per_update ? r.accepted >= per_update : r.frames >= cfg_.ppo().num_steps();
  }

  // The front round's episodes in slot order to the training thread; the curves take their returns in the
  // same order, so they too are the round's, not the arrivals'.
  void start_training() {
    Round r = std::move(rounds_.front());
    rounds_.pop_front();
    if (r.index != trained_)
      throw std::logic_error(fmt::format("PPO: round {} ready before update {}", r.index, trained_));
    std::vector<ppo::Trajectory> batch;
    int64_t step = int64_t(steps_after_.at(trained_));
    for (size_t s = 0; s < r.slots.size(); ++s) {
      if (!r.slots[s]) continue;  // abandoned
      const auto& sum = r.summaries[s];
      ++episodes_;
      returns_.push_back(sum.episode_return());
      if (returns_.size() > kReturnWindow) returns_.pop_front();
      step += int64_t(r.slots[s]->size());
      std::vector<std::pair<std::string, double>> sc = {{"charts/episodic_return", sum.episode_return()},
                                                        {"charts/episodic_length", double(sum.steps())}};
      for (auto& [k, v] : sum.metrics()) sc.push_back({"physics/" + k, v});
      tb_->scalars(sc, step);
      batch.push_back(std::move(*r.slots[s]));
    }
    in_training_frames_ = r.frames;
    training_ = std::async(std::launch::async,
                           [this, b = std::move(batch)]() mutable { return L_->update(std::move(b)); });
  }

  // Keeps the weights every open round and the next one may name: lag + 2 versions.
  void publish(uint64_t updates, uint64_t global_step) {
    version_after_[updates] = L_->version();
    steps_after_[updates] = global_step;
    published_.push_back(make_weights(*L_, cfg_.policy()));
    while (published_.size() > lag() + 2) published_.pop_front();
  }

  // A lagged run's checkpoint after update i carries the weights that act rounds i .. i + lag - 1 (those
  // after updates i - lag .. i - 1), so a resume acts them with what the uninterrupted run did.
  std::map<std::string, std::string> lagged_weights_extras() const {
    std::map<std::string, std::string> x;
    for (uint64_t back = 1; back <= lag() && back <= trained_; ++back) {
      auto v = version_after_.find(trained_ - back);
      if (v == version_after_.end()) continue;
      // The blob and its version, not the wire message: its architecture text depends on which policy
      // fields the config file spelt out, which a resume (from the resolved config.pbtxt) changes.
      if (const wire::Weights* w = weights(v->second + 1)) {
        x[fmt::format("lagged_blob_{}", back)] = w->blob();
        x[fmt::format("lagged_version_{}", back)] = std::to_string(v->second);
        x[fmt::format("lagged_steps_{}", back)] = std::to_string(steps_after_.at(trained_ - back));
      }
    }
    return x;
  }

  void restore_lagged_weights(const std::map<std::string, std::string>& extras) {
    first_known_ = trained_;
    for (uint64_t back = std::min<uint64_t>(lag(), trained_); back >= 1; --back) {
      auto blob = extras.find(fmt::format("lagged_blob_{}", back));
      auto version = extras.find(fmt::format("lagged_version_{}", back));
      if (blob == extras.end() || version == extras.end()) {
        if (opt_.resume)
          spdlog::warn(
              "PPO: the checkpoint has no weights of update {} (max_policy_lag {}): round {} acts "
              "with the current weights, so this run departs from the uninterrupted one",
              trained_ - back, lag(), trained_);
        continue;
      }
      wire::Weights w = make_weights(std::stoull(version->second), blob->second, cfg_.policy());
      version_after_[trained_ - back] = std::stoull(version->second);
      auto st = extras.find(fmt::format("lagged_steps_{}", back));
      steps_after_[trained_ - back] = st == extras.end() ? 0 : std::stoull(st->second);
      first_known_ = std::min(first_known_, trained_ - back);
      published_.push_back(std::move(w));
    }
  }

  void checkpoint(bool on_schedule) {
    std::map<std::string, std::string> extras = lagged_weights_extras();
    extras["config_hash"] = config_hash(cfg_);
    extras["episodes"] = std::to_string(episodes_);
    extras["returns"] = encode_doubles(returns_);
    std::optional<double> metric;
    if (on_schedule && !returns_.empty()) metric = mean_return();
    // Off-schedule checkpoints go before a scheduled one is written, and one is kept beside the newest
    // keep_checkpoints: neither pushes a scheduled checkpoint out of the kept set.
    if (on_schedule) remove_off_schedule_checkpoints();
    L_->save_checkpoint(opt_.run_dir, metric, extras,
                        cfg_.learner().keep_checkpoints() + (on_schedule ? 0 : 1));
    last_checkpoint_ = trained_;
  }

  // Checkpoints a SIGTERM wrote between scheduled ones: the run that was not stopped has none.
  void remove_off_schedule_checkpoints() {
    const uint64_t every = cfg_.learner().checkpoint_every();
    for (auto& e : fs::directory_iterator(opt_.run_dir)) {
      const std::string n = e.path().filename().string();
      unsigned long long it = 0;
      if (std::sscanf(n.c_str(), "ckpt_%llu.fishckpt", &it) != 1 || it >= trained_ || it % every == 0)
        continue;
      std::error_code ec;
      fs::remove(e.path(), ec);
      spdlog::info("PPO: removed {}, written off schedule by a stop", n);
    }
  }

  void finish_update(ppo::UpdateStats st, double now_s) {
    ++trained_;
    in_training_frames_ = 0;
    auto named = st.named();
    named.push_back({"charts/mean_return_last20", mean_return()});
    named.push_back({"charts/episodes", double(episodes_)});
    csv_->row(named);
    // Wall-clock rates go to TensorBoard only: progress.csv is the run's, the same on every re-run.
    if (now_s > 0 && start_s_ >= 0)
      named.push_back(
          {"charts/SPS", double(st.global_step - start_steps_) / std::max(1e-9, now_s - start_s_)});
    tb_->scalars(named, int64_t(st.global_step));
    publish(trained_, st.global_step);
    spdlog::info(
        "update {}: steps {} policy_loss {:.4f} value_loss {:.4f} approx_kl {:.4f} clipfrac {:.3f} "
        "explained_var {:.3f} mean return(last 20) {:.1f}",
        st.iteration, st.global_step, st.policy_loss, st.value_loss, st.approx_kl, st.clipfrac,
        st.explained_variance, mean_return());
    if (st.global_step >= cfg_.job().total_steps()) done_ = true;
    if (done_ || st.iteration % cfg_.learner().checkpoint_every() == 0) checkpoint(true);
  }

  RunConfig cfg_;
  PpoJobOptions opt_;
  std::unique_ptr<ppo::PpoLearner> L_;
  std::unique_ptr<ppo::ProgressCsv> csv_;
  std::unique_ptr<ppo::TensorboardWriter> tb_;
  std::deque<wire::Weights> published_;
  std::map<uint64_t, uint64_t> version_after_, steps_after_;  // by updates done: learner version, global step
  uint64_t first_known_ = 0;  // the earliest update whose weights this process has
  std::future<ppo::UpdateStats> training_;
  std::deque<Round> rounds_;  // open rounds, the next to train first
  uint64_t trained_ = 0, next_round_ = 0, last_checkpoint_ = ~0ull, in_training_frames_ = 0;
  uint64_t episodes_ = 0, start_steps_ = 0, abandoned_ = 0, abandoned_in_a_row_ = 0;
  std::string last_abandoned_;
  double start_s_ = -1;
  std::deque<double> returns_;
  bool done_ = false;
};

}  // namespace

std::unique_ptr<Job> make_ppo_job(const RunConfig& cfg, const PpoJobOptions& opt) {
  return std::make_unique<PpoJob>(cfg, opt);
}

}  // namespace fishrl
