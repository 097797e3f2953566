// A list of evaluation jobs run as one job (the pipeline's checkpoint evaluations and refinement check).
// Consecutive ones that send no weights (trig gaits) run at once, so a refinement check's gaits spread over
// the workers; one that sends weights (a checkpoint: its own weights version) runs alone. Each hands its
// result over (on_shutdown) in list order, whatever order the episodes end in, so a summary's rows do not
// depend on the workers.
#pragma once
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "job.h"

namespace fishrl {

class EvalSequenceJob final : public Job {
 public:
  struct Eval {
    std::function<std::unique_ptr<Job>()> make;
    bool sends_weights = true;
  };
  explicit EvalSequenceJob(std::vector<Eval> evals) : evals_(std::move(evals)) {}
  std::string name() const override { return "eval-sequence"; }
  void poll(LeaseTable& table, double now_s) override;
  // An episode goes to the evaluation that queued it (and is moved, not copied); others' are ignored.
  void on_episode(CompletedEpisode&& ep) override;
  // The evaluation that queued it reports its own failure through its callback; the sequence goes on.
  void on_abandoned(const wire::EpisodeSpec& spec, const std::string& reason) override;
  bool done() const override;
  // Only a checkpoint's evaluation sends weights, and it runs alone.
  const wire::Weights* weights(uint64_t v) const override;
  uint64_t latest_weights_version() const override;
  std::string status(double now_s) const override;
  void on_shutdown() override;
  // How many evaluations are running now (started, not yet handed over).
  size_t running() const { return running_.size(); }

 private:
  struct Running {
    std::unique_ptr<Job> job;
    bool sends_weights;
  };
  std::vector<Eval> evals_;
  size_t next_ = 0;
  uint64_t abandoned_ = 0;
  std::deque<Running> running_;     // in list order
  std::map<uint64_t, Job*> owner_;  // episode id -> the running evaluation that queued it
};

}  // namespace fishrl
