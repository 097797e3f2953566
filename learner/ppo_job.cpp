#include "ppo_job.h"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <deque>
#include <filesystem>
#include <future>
#include <numeric>
#include <thread>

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

class PpoJob final : public Job {
 public:
  PpoJob(const RunConfig& cfg, const PpoJobOptions& opt) : cfg_(cfg), opt_(opt) {
    policy::set_torch_threads(learner_threads(cfg), 1);
    L_ = std::make_unique<ppo::PpoLearner>(learner_options(cfg));
    if (opt.resume) {
      auto extras = L_->load_checkpoint(opt.run_dir);
      if (auto it = extras.find("config_hash"); it != extras.end() && it->second != config_hash(cfg))
        spdlog::warn("resuming with a config that differs from the checkpoint's (hash {} vs {})",
                     config_hash(cfg), it->second);
      if (auto it = extras.find("episodes"); it != extras.end()) episodes_ = std::stoull(it->second);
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
    fs::create_directories(opt.run_dir);
    csv_ = std::make_unique<ppo::ProgressCsv>(opt.run_dir + "/progress.csv");
    tb_ = std::make_unique<ppo::TensorboardWriter>(opt.run_dir + "/tb");
    publish();
  }

  std::string name() const override { return "ppo"; }

  void poll(LeaseTable& table, double now_s) override {
    if (start_s_ < 0) start_s_ = now_s, start_steps_ = L_->counters().global_step;
    const uint32_t max_lag = cfg_.learner().max_policy_lag();
    if (training_.valid()) {
      if (training_.wait_for(std::chrono::seconds(0)) == std::future_status::ready)
        finish_update(training_.get(), now_s);
      else if (max_lag == 0)
        return;  // synchronous: nothing is leased while the next weights are being made
    }
    if (done_) return;
    const uint64_t need = cfg_.ppo().num_steps();
    const uint64_t per_update = cfg_.ppo().episodes_per_update();
    const uint64_t max_steps = cfg_.env().max_steps();
    if (max_lag > 0) {
      // Asynchronous: train as soon as a round is in, while episodes of older versions (within
      // max_policy_lag) keep coming; keep about a round of episodes in flight at all times.
      if (!training_.valid() && round_ready()) start_training();
      const uint64_t round = per_update ? per_update : (need + max_steps - 1) / max_steps;
      const uint64_t in_flight = std::max<uint64_t>(2, round);
      while (outstanding_ < in_flight) queue_episode(table);
      return;
    }
    if (round_ready() && outstanding_ == 0) {
      start_training();
      return;
    }
    // Queue enough episodes to finish the round (a round of frames assumes each runs to the time limit).
    if (per_update)
      while (batch_.size() + outstanding_ < per_update) queue_episode(table);
    else
      while (frames_ + outstanding_ * max_steps < need) queue_episode(table);
  }

  // A round is num_steps frames, or with ppo.episodes_per_update N episodes whatever their length.
  bool round_ready() const {
    const uint64_t per_update = cfg_.ppo().episodes_per_update();
    return per_update ? batch_.size() >= per_update : frames_ >= cfg_.ppo().num_steps();
  }

  void start_training() {
    // One round's worth of frames, oldest first; in asynchronous mode the rest waits for the next round and
    // whatever is now beyond the lag bound (relative to the weights being updated) is dropped and counted.
    std::vector<ppo::Trajectory> batch, rest;
    const uint64_t current = L_->version(), need = cfg_.ppo().num_steps();
    const uint64_t per_update = cfg_.ppo().episodes_per_update();
    uint64_t taken = 0;
    for (auto& t : batch_) {
      if (current - t.weights_version > cfg_.learner().max_policy_lag()) {
        ++stale_;
        continue;
      }
      if (per_update ? batch.size() < per_update : taken < need) {
        taken += t.size();
        batch.push_back(std::move(t));
      } else {
        rest.push_back(std::move(t));
      }
    }
    batch_.swap(rest);
    frames_ = 0;
    for (auto& t : batch_) frames_ += t.size();
    // Asynchronous rounds of a few episodes can lose them all to the lag bound while the last update ran:
    // nothing to train on, wait for the next.
    if (batch.empty()) return;
    training_ = std::async(std::launch::async,
                           [this, b = std::move(batch)]() mutable { return L_->update(std::move(b)); });
  }

  void queue_episode(LeaseTable& table) {
    // next_seed_ starts at 0 in every learner process: the iteration's offset starts a resumed run on other
    // seeds than the run's first iteration had.
    const uint64_t n = next_seed_++ + 7919ull * L_->counters().iteration;
    table.add_episode(episode_spec(cfg_, network_policy(wire_version(*L_), false),
                                   episode_seed(SeedStream::kTraining, cfg_.seed(), n), "ppo"));
    ++outstanding_;
  }

  void on_episode(CompletedEpisode&& ep) override {
    if (outstanding_) --outstanding_;
    ++episodes_;
    abandoned_in_a_row_ = 0;
    const double ret = ep.summary.episode_return();
    returns_.push_back(ret);
    if (returns_.size() > 20) returns_.pop_front();
    const int64_t step = int64_t(L_->counters().global_step + frames_);
    std::vector<std::pair<std::string, double>> sc = {{"charts/episodic_return", ret},
                                                      {"charts/episodic_length", double(ep.summary.steps())}};
    for (auto& [k, v] : ep.summary.metrics()) sc.push_back({"physics/" + k, v});
    tb_->scalars(sc, step);
    ppo::Trajectory t = to_trajectory(ep.spec, ep.chunks);
    // Synchronous rounds train only on the current version; asynchronous mode accepts frames up to
    // learner.max_policy_lag versions old and drops (and counts) older ones.
    const uint64_t current = L_->version();
    if (t.weights_version > current || current - t.weights_version > cfg_.learner().max_policy_lag()) {
      ++stale_;
      return;
    }
    frames_ += t.size();
    batch_.push_back(std::move(t));
  }

  // A round needs frames, not that episode: poll queues another in its place (with a fresh seed and the
  // current weights, which also replaces an episode whose weights version is no longer published).
  void on_abandoned(const wire::EpisodeSpec& spec, const std::string& reason) override {
    spdlog::info("PPO: episode {} abandoned; another episode takes its place", spec.episode_id());
    if (outstanding_) --outstanding_;
    ++abandoned_;
    ++abandoned_in_a_row_;
    last_abandoned_ = reason;
  }

  bool done() const override { return done_ && !training_.valid(); }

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
    const double sps = el > 0 ? double(c.global_step + frames_ - start_steps_) / el : 0;
    const double total = double(cfg_.job().total_steps()), done = double(c.global_step + frames_);
    return {name(), total > 0 ? std::min(1.0, done / total) : 1.0,
            sps > 0 ? std::max(0.0, total - done) / sps : -1.0};
  }

  std::string status(double now_s) const override {
    const auto c = L_->counters();
    const double el = start_s_ < 0 ? 0 : now_s - start_s_;
    const double sps = el > 0 ? double(c.global_step + frames_ - start_steps_) / el : 0;
    const double mean =
        returns_.empty() ? 0 : std::accumulate(returns_.begin(), returns_.end(), 0.0) / returns_.size();
    const double left = double(cfg_.job().total_steps()) - double(c.global_step + frames_);
    return fmt::format(
        "iter {} steps {}/{} episodes {}{} {:.0f} frames/s mean return(last {}) {:.1f} ETA {:.0f}s{}",
        c.iteration, c.global_step, cfg_.job().total_steps(), episodes_, abandoned_note(abandoned_), sps,
        returns_.size(), mean, sps > 0 ? std::max(0.0, left) / sps : 0.0,
        training_.valid() ? " [training]" : "");
  }

  void on_shutdown() override {
    if (training_.valid()) finish_update(training_.get(), -1);
    checkpoint();
    tb_->flush();
  }

 private:
  void publish() {
    published_.push_back(make_weights(*L_, cfg_.policy()));
    // Keep every version a lease in flight may still name.
    while (published_.size() > 2 + cfg_.learner().max_policy_lag()) published_.pop_front();
  }

  void checkpoint() {
    std::optional<double> metric;
    if (!returns_.empty()) metric = std::accumulate(returns_.begin(), returns_.end(), 0.0) / returns_.size();
    L_->save_checkpoint(opt_.run_dir, metric,
                        {{"config_hash", config_hash(cfg_)}, {"episodes", std::to_string(episodes_)}},
                        cfg_.learner().keep_checkpoints());
  }

  void finish_update(ppo::UpdateStats st, double now_s) {
    auto named = st.named();
    const double mean =
        returns_.empty() ? 0 : std::accumulate(returns_.begin(), returns_.end(), 0.0) / returns_.size();
    named.push_back({"charts/mean_return_last20", mean});
    named.push_back({"charts/episodes", double(episodes_)});
    named.push_back({"train/stale_episodes_dropped", double(stale_)});
    if (now_s > 0 && start_s_ >= 0)
      named.push_back(
          {"charts/SPS", double(st.global_step - start_steps_) / std::max(1e-9, now_s - start_s_)});
    csv_->row(named);
    tb_->scalars(named, int64_t(st.global_step));
    publish();
    if (st.iteration % cfg_.learner().checkpoint_every() == 0) checkpoint();
    spdlog::info(
        "update {}: steps {} policy_loss {:.4f} value_loss {:.4f} approx_kl {:.4f} clipfrac {:.3f} "
        "mean return(last 20) {:.1f}",
        st.iteration, st.global_step, st.policy_loss, st.value_loss, st.approx_kl, st.clipfrac, mean);
    if (st.global_step >= cfg_.job().total_steps()) {
      done_ = true;
      checkpoint();
    }
  }

  RunConfig cfg_;
  PpoJobOptions opt_;
  std::unique_ptr<ppo::PpoLearner> L_;
  std::unique_ptr<ppo::ProgressCsv> csv_;
  std::unique_ptr<ppo::TensorboardWriter> tb_;
  std::deque<wire::Weights> published_;
  std::future<ppo::UpdateStats> training_;
  std::vector<ppo::Trajectory> batch_;
  uint64_t frames_ = 0, outstanding_ = 0, next_seed_ = 0, episodes_ = 0, stale_ = 0, start_steps_ = 0;
  uint64_t abandoned_ = 0, abandoned_in_a_row_ = 0;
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
