#include "lease_table.h"

namespace fishrl {

const char* to_string(ChunkVerdict v) {
  switch (v) {
    case ChunkVerdict::kAccepted:
      return "accepted";
    case ChunkVerdict::kDuplicate:
      return "duplicate";
    case ChunkVerdict::kStaleAttempt:
      return "stale attempt";
    case ChunkVerdict::kUnknownLease:
      return "unknown lease";
    case ChunkVerdict::kWrongWorker:
      return "lease held by another worker";
    case ChunkVerdict::kOutOfOrder:
      return "out of order";
  }
  return "?";
}

uint64_t LeaseTable::add_episode(wire::EpisodeSpec spec) {
  const uint64_t id = next_episode_id_++;
  spec.set_episode_id(id);
  auto& e = episodes_[id];
  e.spec = std::move(spec);
  queue_.push_back(id);
  return id;
}

std::optional<wire::Lease> LeaseTable::issue(const std::string& worker, double now_s,
                                             double lease_timeout_s) {
  if (queue_.empty() || by_worker_.count(worker)) return std::nullopt;
  const uint64_t eid = queue_.front();
  queue_.pop_front();
  auto& e = episodes_.at(eid);
  e.attempt += 1;
  e.chunks.clear();
  e.next_step = 0;
  const uint64_t lid = next_lease_id_++;
  e.lease_id = lid;
  e.spec.set_attempt(e.attempt);
  leases_[lid] = LeaseEntry{eid, e.attempt, worker, now_s + lease_timeout_s};
  by_worker_[worker] = lid;
  wire::Lease lease;
  lease.set_lease_id(lid);
  *lease.mutable_spec() = e.spec;
  lease.set_deadline_s(lease_timeout_s);
  return lease;
}

ChunkVerdict LeaseTable::on_chunk(const std::string& worker, const wire::FrameChunk& c) {
  auto ep = episodes_.find(c.episode_id());
  auto it = leases_.find(c.lease_id());
  if (it == leases_.end()) {
    ++dropped_chunks_;
    if (ep != episodes_.end() && (ep->second.done || c.attempt() < ep->second.attempt))
      return ep->second.done && c.attempt() == ep->second.attempt ? ChunkVerdict::kDuplicate
                                                                  : ChunkVerdict::kStaleAttempt;
    return ChunkVerdict::kUnknownLease;
  }
  auto& l = it->second;
  if (l.worker != worker) {
    ++dropped_chunks_;
    return ChunkVerdict::kWrongWorker;
  }
  if (l.episode_id != c.episode_id() || l.attempt != c.attempt()) {
    ++dropped_chunks_;
    return ChunkVerdict::kStaleAttempt;
  }
  auto& e = episodes_.at(l.episode_id);
  if (c.chunk_index() < e.chunks.size()) {
    ++dropped_chunks_;
    return ChunkVerdict::kDuplicate;
  }
  bool contiguous = c.chunk_index() == e.chunks.size();
  uint32_t step = e.next_step;
  for (const auto& f : c.frames()) contiguous = contiguous && f.step() == step++;
  if (!contiguous) {
    ++dropped_chunks_;
    requeue(it->first);
    return ChunkVerdict::kOutOfOrder;
  }
  e.next_step = step;
  e.chunks.push_back(c);
  return ChunkVerdict::kAccepted;
}

ChunkVerdict LeaseTable::on_summary(const std::string& worker, const wire::EpisodeSummary& s,
                                    std::optional<CompletedEpisode>* done) {
  done->reset();
  auto it = leases_.find(s.lease_id());
  if (it == leases_.end()) {
    auto ep = episodes_.find(s.episode_id());
    if (ep != episodes_.end() && ep->second.done && ep->second.attempt == s.attempt())
      return ChunkVerdict::kDuplicate;
    return ep != episodes_.end() ? ChunkVerdict::kStaleAttempt : ChunkVerdict::kUnknownLease;
  }
  auto& l = it->second;
  if (l.worker != worker) return ChunkVerdict::kWrongWorker;
  if (l.episode_id != s.episode_id() || l.attempt != s.attempt()) return ChunkVerdict::kStaleAttempt;
  auto& e = episodes_.at(l.episode_id);
  if (s.chunks() != e.chunks.size() || s.steps() != e.next_step || e.chunks.empty()) {
    requeue(it->first);
    return ChunkVerdict::kOutOfOrder;
  }
  CompletedEpisode c;
  c.spec = e.spec;
  c.chunks = std::move(e.chunks);
  c.summary = s;
  c.worker = worker;
  e.chunks.clear();
  e.done = true;
  e.lease_id = 0;
  by_worker_.erase(worker);
  leases_.erase(it);
  ++completed_;
  *done = std::move(c);
  return ChunkVerdict::kAccepted;
}

void LeaseTable::requeue(uint64_t lease_id) {
  auto it = leases_.find(lease_id);
  if (it == leases_.end()) return;
  auto& e = episodes_.at(it->second.episode_id);
  e.chunks.clear();
  e.next_step = 0;
  e.lease_id = 0;
  // Reissued episodes go first: they are the oldest work and a synchronous round waits on them.
  queue_.push_front(it->second.episode_id);
  by_worker_.erase(it->second.worker);
  leases_.erase(it);
  ++reissued_;
}

std::vector<uint64_t> LeaseTable::expire(double now_s) {
  std::vector<uint64_t> ids, out;
  for (auto& [lid, l] : leases_)
    if (now_s > l.deadline_s) ids.push_back(lid);
  for (auto lid : ids) {
    out.push_back(leases_.at(lid).episode_id);
    requeue(lid);
  }
  return out;
}

std::vector<uint64_t> LeaseTable::worker_lost(const std::string& worker) {
  auto it = by_worker_.find(worker);
  if (it == by_worker_.end()) return {};
  const uint64_t eid = leases_.at(it->second).episode_id;
  requeue(it->second);
  return {eid};
}

std::optional<uint64_t> LeaseTable::lease_of(const std::string& worker) const {
  auto it = by_worker_.find(worker);
  if (it == by_worker_.end()) return std::nullopt;
  return it->second;
}

bool LeaseTable::holds(const std::string& worker, uint64_t lease_id) const {
  auto it = leases_.find(lease_id);
  return it != leases_.end() && it->second.worker == worker;
}

}  // namespace fishrl
