#include "eval_sequence.h"

#include <fmt/format.h>

#include <algorithm>

namespace fishrl {

void EvalSequenceJob::poll(LeaseTable& table, double now_s) {
  while (!running_.empty() && running_.front().job->done()) {
    running_.front().job->on_shutdown();
    std::erase_if(owner_, [done = running_.front().job.get()](const auto& o) { return o.second == done; });
    running_.pop_front();
  }
  while (next_ < evals_.size() &&
         (running_.empty() || (!evals_[next_].sends_weights && !running_.front().sends_weights))) {
    running_.push_back({evals_[next_].make(), evals_[next_].sends_weights});
    ++next_;
  }
  for (auto& r : running_) {
    if (r.job->done()) continue;
    const uint64_t first = table.next_episode_id();
    r.job->poll(table, now_s);
    for (uint64_t id = first; id < table.next_episode_id(); ++id) owner_[id] = r.job.get();
  }
}

void EvalSequenceJob::on_episode(CompletedEpisode&& ep) {
  const auto it = owner_.find(ep.spec.episode_id());
  if (it == owner_.end()) return;  // not one of this sequence's
  Job* job = it->second;
  owner_.erase(it);
  job->on_episode(std::move(ep));
}

void EvalSequenceJob::on_abandoned(const wire::EpisodeSpec& spec, const std::string& reason) {
  const auto it = owner_.find(spec.episode_id());
  if (it == owner_.end()) return;
  ++abandoned_;
  Job* job = it->second;
  owner_.erase(it);
  job->on_abandoned(spec, reason);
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
  owner_.clear();
}

}  // namespace fishrl
