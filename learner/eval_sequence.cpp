#include "eval_sequence.h"

#include <fmt/format.h>

#include <algorithm>

namespace fishrl {

void EvalSequenceJob::poll(LeaseTable& table, double now_s) {
  while (!running_.empty() && running_.front().job->done()) {
    running_.front().job->on_shutdown();
    running_.pop_front();
  }
  while (next_ < evals_.size() &&
         (running_.empty() || (!evals_[next_].sends_weights && !running_.front().sends_weights))) {
    running_.push_back({evals_[next_].make(), evals_[next_].sends_weights});
    ++next_;
  }
  for (auto& r : running_)
    if (!r.job->done()) r.job->poll(table, now_s);
}

void EvalSequenceJob::on_episode(CompletedEpisode&& ep) {
  for (size_t k = 0; k < running_.size(); ++k)
    running_[k].job->on_episode(k + 1 == running_.size() ? std::move(ep) : CompletedEpisode(ep));
}

void EvalSequenceJob::on_abandoned(const wire::EpisodeSpec& spec, const std::string& reason) {
  ++abandoned_;
  for (auto& r : running_) r.job->on_abandoned(spec, reason);
}

bool EvalSequenceJob::done() const {
  return next_ == evals_.size() &&
         std::all_of(running_.begin(), running_.end(), [](const Running& r) { return r.job->done(); });
}

const wire::Weights* EvalSequenceJob::weights(uint64_t v) const {
  return running_.empty() ? nullptr : running_.front().job->weights(v);
}

uint64_t EvalSequenceJob::latest_weights_version() const {
  return running_.empty() ? 0 : running_.front().job->latest_weights_version();
}

std::string EvalSequenceJob::status(double) const {
  return fmt::format("evaluating {}/{}{}", next_, evals_.size(), abandoned_note(abandoned_));
}

void EvalSequenceJob::on_shutdown() {
  for (auto& r : running_) r.job->on_shutdown();
  running_.clear();
}

}  // namespace fishrl
