#include "lease_table.h"

#include <fmt/format.h>

namespace fishrl {
namespace {

std::string join(const google::protobuf::RepeatedField<double>& v) {
  std::string out;
  for (double x : v) out += fmt::format("{}{:g}", out.empty() ? "" : ",", x);
  return out;
}

std::string spec_text(const wire::EpisodeSpec& s) {
  const auto& env = s.env();
  const std::string world =
      env.has_fish() ? fmt::format("fish {} cells/L Re {:g}", env.fish().resolution(), env.fish().reynolds())
      : env.has_pendulum() ? std::string("pendulum")
                           : std::string("no env");
  std::string policy = "no policy";
  const auto& p = s.policy();
  if (p.has_gait())
    policy = fmt::format("trig gait A [{}] omega {:g} phase [{}]", join(p.gait().amplitude()),
                         p.gait().omega(), join(p.gait().phase()));
  else if (p.has_network())
    policy = fmt::format("network weights v{}{}", p.network().weights_version(),
                         p.network().deterministic() ? " deterministic" : "");
  else if (p.has_fixed())
    policy = "fixed policy";
  return fmt::format("{} episode, seed {}, {}, {} steps, {}", s.tag().empty() ? "untagged" : s.tag(),
                     s.seed(), world, env.max_steps(), policy);
}

const char* advice(AttemptFailure f) {
  switch (f) {
    case AttemptFailure::kWorkerError:
      return "the workers cannot run this spec: their logs have the exception; run the episode alone "
             "(fishrl-episode) to reproduce it, then fix the config or the environment";
    case AttemptFailure::kWorkerLost:
      return "its workers died or restarted while running it: if they crashed (their logs; dmesg for the "
             "OOM killer) this episode kills workers; if they were stopped on purpose, raise "
             "learner.max_episode_attempts";
    case AttemptFailure::kLeaseExpired:
      return "it outlasted its lease every time: raise network.lease_timeout_s if episodes this long are "
             "expected, else a worker hangs on it (see its log)";
    case AttemptFailure::kBrokenStream:
      return "its frames arrived broken every time: look for dropped sends in the worker logs and check "
             "network.max_message_bytes against network.chunk_frames";
  }
  return "";
}

std::string text(const FailedAttempt& f) {
  std::string t = to_string(f.kind);
  if (!f.detail.empty()) t += ": " + f.detail;
  for (char& c : t)
    if (c == '\n' || c == '\r') c = ' ';  // one log line
  return t;
}

}  // namespace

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

const char* to_string(AttemptFailure f) {
  switch (f) {
    case AttemptFailure::kLeaseExpired:
      return "lease expired";
    case AttemptFailure::kWorkerLost:
      return "worker lost";
    case AttemptFailure::kWorkerError:
      return "worker error";
    case AttemptFailure::kBrokenStream:
      return "broken chunk stream";
  }
  return "?";
}

std::string AbandonedEpisode::reason() const { return failures.empty() ? "" : text(failures.back()); }

std::string describe(const AbandonedEpisode& a) {
  const std::string last = a.reason();
  std::string before;
  bool alike = true;
  for (size_t i = 0; i + 1 < a.failures.size(); ++i) {
    const std::string t = text(a.failures[i]);
    before += (i ? "; " : "") + t;
    alike = alike && t == last;
  }
  // The same failure every time is the deterministic case, and the one to say plainly.
  const std::string history = before.empty() ? ""
                              : alike        ? " (every attempt the same)"
                                             : " (before: " + before + ")";
  const std::string unstarted =
      a.never_started ? fmt::format("; {} more leases were never started", a.never_started) : "";
  return fmt::format("episode {} abandoned after {} failed attempts ({}); last: {}{}{}. What to do: {}",
                     a.spec.episode_id(), a.failures.size(), spec_text(a.spec), last, history, unstarted,
                     a.failures.empty() ? "" : advice(a.failures.back().kind));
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
  leases_[lid] = LeaseEntry{eid, e.attempt, worker, now_s + lease_timeout_s, lease_timeout_s};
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
    if (ep != episodes_.end() && (ep->second.done || c.attempt() < ep->second.attempt))
      return ep->second.done && c.attempt() == ep->second.attempt ? ChunkVerdict::kDuplicate
                                                                  : ChunkVerdict::kStaleAttempt;
    return ChunkVerdict::kUnknownLease;
  }
  auto& l = it->second;
  if (l.worker != worker) return ChunkVerdict::kWrongWorker;
  if (l.episode_id != c.episode_id() || l.attempt != c.attempt()) return ChunkVerdict::kStaleAttempt;
  l.started = true;  // even a chunk out of order: the worker ran it
  auto& e = episodes_.at(l.episode_id);
  if (c.chunk_index() < e.chunks.size()) return ChunkVerdict::kDuplicate;
  bool contiguous = c.chunk_index() == e.chunks.size();
  uint32_t step = e.next_step;
  for (const auto& f : c.frames()) contiguous = contiguous && f.step() == step++;
  if (!contiguous) {
    const uint32_t first = c.frames_size() ? c.frames(0).step() : 0;
    fail(it->first, AttemptFailure::kBrokenStream,
         fmt::format("chunk {} from step {} arrived where chunk {} from step {} was due", c.chunk_index(),
                     first, e.chunks.size(), e.next_step));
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
  l.started = true;
  auto& e = episodes_.at(l.episode_id);
  if (s.chunks() != e.chunks.size() || s.steps() != e.next_step || e.chunks.empty()) {
    fail(it->first, AttemptFailure::kBrokenStream,
         fmt::format("the summary says {} chunks, {} steps; {} chunks, {} steps arrived", s.chunks(),
                     s.steps(), e.chunks.size(), e.next_step));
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

std::optional<uint64_t> LeaseTable::fail(uint64_t lease_id, AttemptFailure kind, std::string detail) {
  auto it = leases_.find(lease_id);
  if (it == leases_.end()) return std::nullopt;
  const uint64_t eid = it->second.episode_id;
  const bool started = it->second.started;
  by_worker_.erase(it->second.worker);
  leases_.erase(it);
  auto ep = episodes_.find(eid);
  Episode& e = ep->second;
  if (started)
    e.failures.push_back({kind, std::move(detail)});
  else
    ++e.never_started;
  if (e.failures.size() >= max_attempts_) {
    abandoned_list_.push_back({std::move(e.spec), std::move(e.failures), e.never_started});
    episodes_.erase(ep);  // its chunks go with it; late ones from its worker are unknown, and cancelled
    ++abandoned_;
    return std::nullopt;
  }
  e.chunks.clear();
  e.next_step = 0;
  e.lease_id = 0;
  // Reissued episodes go first: they are the oldest work and a synchronous round waits on them.
  queue_.push_front(eid);
  ++reissued_;
  return eid;
}

std::vector<uint64_t> LeaseTable::expire(double now_s) {
  std::vector<uint64_t> lids, out;
  for (auto& [lid, l] : leases_)
    if (now_s > l.deadline_s) lids.push_back(lid);
  for (auto lid : lids) {
    const double timeout_s = leases_.at(lid).timeout_s;
    if (auto eid =
            fail(lid, AttemptFailure::kLeaseExpired, fmt::format("no summary within {:g} s", timeout_s)))
      out.push_back(*eid);
  }
  return out;
}

std::vector<uint64_t> LeaseTable::worker_lost(const std::string& worker, const std::string& why) {
  auto it = by_worker_.find(worker);
  if (it == by_worker_.end()) return {};
  if (auto eid = fail(it->second, AttemptFailure::kWorkerLost, why)) return {*eid};
  return {};
}

std::vector<uint64_t> LeaseTable::worker_error(const std::string& worker, const std::string& message) {
  auto it = by_worker_.find(worker);
  if (it == by_worker_.end()) return {};
  if (auto eid = fail(it->second, AttemptFailure::kWorkerError, message)) return {*eid};
  return {};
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

bool LeaseTable::confirm(const std::string& worker, uint64_t lease_id) {
  auto it = leases_.find(lease_id);
  if (it == leases_.end() || it->second.worker != worker) return false;
  it->second.started = true;
  return true;
}

// Resolved episodes stay resolved and new ones get higher ids, so the answer only moves up: the scan starts
// where the last one ended, not at the run's first episode (the daemon asks every tick).
uint64_t LeaseTable::first_unresolved_episode() const {
  for (auto it = episodes_.lower_bound(unresolved_from_); it != episodes_.end(); ++it)
    if (!it->second.done) return unresolved_from_ = it->first;
  return unresolved_from_ = next_episode_id_;
}

}  // namespace fishrl
