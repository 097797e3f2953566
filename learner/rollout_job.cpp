// The ROLLOUT job (declared in job.h).
#include <spdlog/fmt/fmt.h>

#include <deque>
#include <numeric>

#include "episode_specs.h"
#include "job.h"

namespace fishrl {
namespace {

class RolloutJob final : public Job {
 public:
  explicit RolloutJob(const RunConfig& cfg) : cfg_(cfg), total_(cfg.job().episodes()) {}
  std::string name() const override { return "rollout"; }

  void poll(LeaseTable& table, double now_s) override {
    if (start_s_ < 0) start_s_ = now_s;
    while (queued_ < total_) {
      table.add_episode(episode_spec(cfg_, job_policy(cfg_.job()),
                                     episode_seed(SeedStream::kTraining, cfg_.seed(), queued_), "rollout"));
      ++queued_;
    }
  }

  void on_episode(CompletedEpisode&& ep) override {
    ++done_;
    for (auto& c : ep.chunks) frames_ += c.frames_size();
    returns_.push_back(ep.summary.episode_return());
    if (returns_.size() > 20) returns_.pop_front();
  }

  // Counted, not replaced: a rollout's episodes are its config's, and one that fails every attempt would
  // fail again under another seed; the run ends with what it has and says how many are missing.
  void on_abandoned(const wire::EpisodeSpec&, const std::string& reason) override {
    ++abandoned_;
    last_reason_ = reason;
  }

  bool done() const override { return done_ + abandoned_ >= total_; }

  std::string failure() const override {
    if (!done() || !abandoned_) return {};
    return fmt::format("{} of {} episodes abandoned (last: {})", abandoned_, total_, last_reason_);
  }

  JobProgress progress(double now_s) const override {
    const double el = start_s_ < 0 ? 0 : now_s - start_s_;
    const uint64_t ended = done_ + abandoned_;
    return {name(), total_ ? double(ended) / double(total_) : 1.0,
            ended ? el / ended * (total_ - ended) : -1};
  }

  std::string status(double now_s) const override {
    const double el = start_s_ < 0 ? 0 : now_s - start_s_;
    const double mean =
        returns_.empty() ? 0 : std::accumulate(returns_.begin(), returns_.end(), 0.0) / returns_.size();
    const uint64_t ended = done_ + abandoned_;
    const double eta = ended ? el / ended * (total_ - ended) : 0;
    return fmt::format("episodes {}/{}{} frames {} ({:.0f}/s) mean return(last {}) {:.2f} ETA {:.0f}s", done_,
                       total_, abandoned_note(abandoned_), frames_, el > 0 ? frames_ / el : 0.0,
                       returns_.size(), mean, eta);
  }

 private:
  RunConfig cfg_;
  uint64_t total_, queued_ = 0, done_ = 0, abandoned_ = 0, frames_ = 0;
  std::string last_reason_;
  double start_s_ = -1;
  std::deque<double> returns_;
};

}  // namespace

std::unique_ptr<Job> make_rollout_job(const RunConfig& cfg) { return std::make_unique<RolloutJob>(cfg); }

}  // namespace fishrl
