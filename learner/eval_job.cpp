#include "eval_job.h"

#include <spdlog/fmt/fmt.h>

#include <chrono>
#include <cstdio>
#include <future>
#include <set>

#include "checkpoint.h"
#include "env_shape.h"
#include "episode_specs.h"
#include "eval_report.h"
#include "policy_runtime.h"
#include "wire_weights.h"

namespace fishrl {
namespace {

class EvalJob final : public Job {
 public:
  EvalJob(const RunConfig& cfg, const std::string& checkpoint, uint32_t episodes, EvalDone on_done)
      : cfg_(cfg), total_(episodes), on_done_(std::move(on_done)), checkpoint_(checkpoint) {
    policy::set_torch_threads(1, 1);
    // Reading the file and checking it against the architecture is off the event loop, which must keep
    // heartbeating; the policy alone is read (no learner, no optimizer state).
    loading_ = std::async(std::launch::async, [cfg, checkpoint] {
      auto p = ppo::load_checkpoint_policy(checkpoint, cfg.policy(), env_shape(cfg.env()));
      return make_weights(p.version, std::move(p.blob), cfg.policy());
    });
  }
  std::string name() const override { return "eval"; }
  void poll(LeaseTable& table, double) override {
    if (loading_.valid()) {
      if (loading_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
      try {
        weights_ = loading_.get();
      } catch (const std::exception& e) {
        load_error_ = checkpoint_ + ": " + e.what();
        return;
      }
    }
    if (!load_error_.empty()) return;
    while (queued_ < total_) {
      mine_.insert(
          table.add_episode(episode_spec(cfg_, network_policy(weights_.version(), true),
                                         episode_seed(SeedStream::kEval, cfg_.seed(), queued_), "eval")));
      ++queued_;
    }
  }
  // Only its own: in a pipeline, an episode of the stage before (PPO's last asynchronous ones) may end now,
  // and taking it would shift every later evaluation's result onto the wrong checkpoint.
  void on_episode(CompletedEpisode&& ep) override {
    if (mine_.count(ep.spec.episode_id())) results_.push_back(ep.summary);
  }
  // Not replaced: an evaluation is of its episodes; one that cannot run makes the evaluation fail, said so
  // in the JSON (or to on_done) instead of a mean over what happened to run. Only its own, as on_episode.
  void on_abandoned(const wire::EpisodeSpec& spec, const std::string& reason) override {
    if (mine_.count(spec.episode_id())) abandoned_.push_back({spec.episode_id(), reason});
  }
  bool done() const override { return !load_error_.empty() || results_.size() + abandoned_.size() >= total_; }
  // Standalone (--eval) only: with on_done the caller hears of it there and decides.
  std::string failure() const override { return done() && !on_done_ ? failed() : ""; }
  const wire::Weights* weights(uint64_t v) const override {
    return !loading_.valid() && v == weights_.version() ? &weights_ : nullptr;
  }
  uint64_t latest_weights_version() const override { return loading_.valid() ? 0 : weights_.version(); }
  std::string status(double) const override {
    if (loading_.valid()) return "eval: loading " + checkpoint_;
    return fmt::format("eval {}/{} episodes{}", results_.size(), total_, abandoned_note(abandoned_.size()));
  }
  void on_shutdown() override {
    if (on_done_) {
      on_done_(results_, failed());
      return;
    }
    const std::string json =
        eval_report_json({checkpoint_, weights_.version(), results_, abandoned_, failed()});
    std::printf("%s\n", json.c_str());
    std::fflush(stdout);
  }

 private:
  // Empty when every episode ran.
  std::string failed() const {
    if (!load_error_.empty()) return "evaluation failed: cannot load " + load_error_;
    if (abandoned_.empty()) return {};
    return fmt::format("evaluation failed: {} of {} episodes abandoned (last: {})", abandoned_.size(), total_,
                       abandoned_.back().second);
  }

  RunConfig cfg_;
  uint32_t total_, queued_ = 0;
  EvalDone on_done_;
  wire::Weights weights_;
  std::string checkpoint_;
  std::future<wire::Weights> loading_;  // valid until the weights are taken
  std::string load_error_;
  std::vector<wire::EpisodeSummary> results_;
  std::vector<std::pair<uint64_t, std::string>> abandoned_;  // episode id, reason
  std::set<uint64_t> mine_;                                  // the episode ids this evaluation queued
};

}  // namespace

std::unique_ptr<Job> make_eval_job(const RunConfig& cfg, const std::string& checkpoint, uint32_t episodes,
                                   EvalDone on_done) {
  return std::make_unique<EvalJob>(cfg, checkpoint, episodes, std::move(on_done));
}

}  // namespace fishrl
