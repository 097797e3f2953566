#include "message_handler.h"

#include <spdlog/spdlog.h>

#include "worker_network.h"

namespace fishrl {

std::string printable_peer(const std::string& id) {
  std::string out;
  for (unsigned char c : id.substr(0, 48)) {
    if (c >= 32 && c < 127) {
      out.push_back(char(c));
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out.push_back(hex[c >> 4]);
      out.push_back(hex[c & 15]);
    }
  }
  if (id.size() > 48) out += "...";
  return out;
}

MessageHandler::MessageHandler(const RunConfig& cfg, WorkerRegistry& registry, LeaseTable& table, Job& job,
                               AcceptSink sink)
    : cfg_(cfg),
      registry_(registry),
      table_(table),
      job_(job),
      sink_(std::move(sink)),
      faults_(cfg.learner().log_faults_per_minute()),
      heartbeat_s_(cfg.network().heartbeat_interval_ms() / 1000.0),
      dead_after_s_(cfg.network().heartbeat_interval_ms() / 1000.0 * cfg.network().heartbeat_liveness()),
      worker_network_(worker_network(cfg.network())) {}

wire::Envelope MessageHandler::heartbeat() const {
  wire::Envelope env;
  env.mutable_heartbeat()->set_weights_version(job_.latest_weights_version());
  // In every heartbeat, not only the answer to a Hello: whichever reaches a fresh connection first configures
  // the worker before it asks for work.
  *env.mutable_heartbeat()->mutable_network() = worker_network_;
  return env;
}

void MessageHandler::fault(const std::string& kind, const std::string& peer, const std::string& detail) {
  uint64_t suppressed = 0;
  if (faults_.allow(kind, peer, &suppressed))
    spdlog::warn("fault '{}' from peer {}: {}{}", kind, printable_peer(peer), detail,
                 suppressed ? fmt::format(" ({} more suppressed)", suppressed) : "");
}

void MessageHandler::send(std::vector<Outgoing>& out, const std::string& to, wire::Envelope&& env,
                          double now_s) {
  if (auto* w = registry_.find(to)) w->last_sent_s = now_s;
  out.push_back({to, std::move(env)});
}

void MessageHandler::send_error(std::vector<Outgoing>& out, const std::string& to, wire::Error::Code code,
                                const std::string& msg, uint64_t lease_id, double now_s) {
  wire::Envelope env;
  auto* e = env.mutable_error();
  e->set_code(code);
  e->set_message(msg);
  e->set_lease_id(lease_id);
  send(out, to, std::move(env), now_s);
}

void MessageHandler::lost(const std::string& worker, const std::string& why) {
  auto eps = table_.worker_lost(worker, why);
  ++stats_.workers_lost;
  if (auto it = records_.find(worker); it != records_.end()) {
    it->second.connected = false, ++it->second.lost;
    it->second.reissued += eps.size();
  }
  spdlog::warn("worker {} lost ({}){}", printable_peer(worker), why,
               eps.empty() ? "" : fmt::format("; episode {} reissued", eps[0]));
}

void MessageHandler::report_abandoned() {
  for (auto& a : table_.take_abandoned()) {
    ++stats_.episodes_abandoned;
    spdlog::warn("{}", describe(a));
    job_.on_abandoned(a.spec, a.reason());
  }
}

void MessageHandler::handle(const std::string& peer, const void* data, size_t size, double now_s,
                            std::vector<Outgoing>& out) {
  ++stats_.messages;
  wire::Envelope env;
  std::string detail;
  const DecodeStatus st = decode_envelope(data, size, &env, &detail);
  WorkerEntry* w = registry_.find(peer);
  if (st != DecodeStatus::kOk) {
    ++stats_.bad_messages;
    fault(to_string(st), peer, detail.empty() ? fmt::format("{} bytes", size) : detail);
    // Only registered peers hear back: answering anonymous garbage would make us a reflector.
    if (w) {
      w->last_seen_s = now_s;
      send_error(out, peer,
                 st == DecodeStatus::kBadVersion ? wire::Error::BAD_PROTOCOL : wire::Error::BAD_MESSAGE,
                 std::string("message rejected: ") + to_string(st) + (detail.empty() ? "" : ": " + detail), 0,
                 now_s);
    } else if (st == DecodeStatus::kBadVersion && env.has_hello()) {
      wire::Envelope e;
      e.mutable_error()->set_code(wire::Error::BAD_PROTOCOL);
      e.mutable_error()->set_message(detail);
      out.push_back({peer, std::move(e)});
    }
    return;
  }
  if (env.has_hello()) return on_hello(peer, env.hello(), now_s, out);
  if (!w) {
    // A chunk from a peer we do not know is usually a late one: sent before its worker was purged (a link
    // that stalled one way) and reissued since. Counted with the dropped chunks, like any stale attempt.
    if (env.has_chunk()) {
      ++stats_.chunks_dropped;
      fault("chunk from unregistered peer", peer,
            fmt::format("episode {} attempt {} chunk {} (a late chunk of a purged worker?)",
                        env.chunk().episode_id(), env.chunk().attempt(), env.chunk().chunk_index()));
    } else {
      fault("unregistered peer", peer, "message before Hello");
    }
    wire::Envelope e;
    e.mutable_error()->set_code(wire::Error::NOT_REGISTERED);
    e.mutable_error()->set_message("send Hello first");
    out.push_back({peer, std::move(e)});
    return;
  }
  w->last_seen_s = now_s;
  switch (env.body_case()) {
    case wire::Envelope::kHeartbeat:
      return on_heartbeat(*w, env.heartbeat(), now_s, out);
    case wire::Envelope::kReady:
      return on_ready(*w, now_s, out);
    case wire::Envelope::kChunk:
      return on_chunk(peer, env.chunk(), now_s, out);
    case wire::Envelope::kSummary:
      return on_summary(peer, env.summary(), now_s, out);
    case wire::Envelope::kWeightsRequest:
      return on_weights_request(peer, env.weights_request().version(), now_s, out);
    case wire::Envelope::kError:
      return on_worker_error(peer, env.error());
    default:
      fault("unexpected message", peer, fmt::format("body {} is learner-to-worker", int(env.body_case())));
  }
}

// A worker's heartbeat names the lease it runs: one we no longer hold for it is cancelled.
void MessageHandler::on_heartbeat(WorkerEntry& w, const wire::Heartbeat& h, double now_s,
                                  std::vector<Outgoing>& out) {
  w.weights_version = std::max(w.weights_version, h.weights_version());
  const uint64_t lid = h.lease_id();
  if (lid && !table_.confirm(w.id, lid)) {
    wire::Envelope c;
    c.mutable_cancel()->set_lease_id(lid);
    send(out, w.id, std::move(c), now_s);
  }
}

void MessageHandler::on_ready(WorkerEntry& w, double now_s, std::vector<Outgoing>& out) {
  // A worker only says Ready when it holds nothing: a lease we think it holds was lost on the way.
  if (table_.lease_of(w.id)) lost(w.id, "it is idle but held a lease");
  w.ready = true;
  dispatch(w.id, now_s, out);  // at once: a fast environment must not wait for the next tick
}

void MessageHandler::on_worker_error(const std::string& peer, const wire::Error& e) {
  spdlog::warn("worker {} reports {}: {}", printable_peer(peer), wire::Error::Code_Name(e.code()),
               e.message());
  // The worker is alive and will say Ready; only its attempt failed (its env threw, say).
  if (e.lease_id() && table_.holds(peer, e.lease_id())) {
    auto eps = table_.worker_error(peer, wire::Error::Code_Name(e.code()) + " " + e.message());
    if (!eps.empty()) spdlog::warn("episode {} reissued after the worker's error", eps[0]);
  }
}

void MessageHandler::on_hello(const std::string& peer, const wire::Hello& h, double now_s,
                              std::vector<Outgoing>& out) {
  const bool known = registry_.find(peer) != nullptr;
  auto held = table_.lease_of(peer);
  if (held && (!h.lease_id() || *held != h.lease_id())) lost(peer, "it restarted");
  if (held && h.lease_id() == *held) table_.confirm(peer, *held);  // reconnected, still running ours
  if (!registry_.hello(peer, now_s)) {
    fault("registry full", peer, fmt::format("{} workers registered", registry_.size()));
    wire::Envelope e;
    e.mutable_error()->set_code(wire::Error::NOT_REGISTERED);
    e.mutable_error()->set_message("learner has reached network.max_workers");
    out.push_back({peer, std::move(e)});
    return;
  }
  registry_.find(peer)->weights_version = h.weights_version();
  if (records_.size() >= kMaxRecords && !records_.count(peer))
    for (auto it = records_.begin(); it != records_.end(); ++it)
      if (!it->second.connected) {
        records_.erase(it);
        break;
      }
  WorkerRecord& rec = records_[peer];
  rec.host = h.hostname(), rec.pid = h.pid(), rec.connected = true;
  spdlog::info("worker {} {} (host {}, pid {})", printable_peer(peer), known ? "re-registered" : "registered",
               h.hostname(), h.pid());
  send(out, peer, heartbeat(), now_s);
}

void MessageHandler::on_chunk(const std::string& peer, const wire::FrameChunk& c, double now_s,
                              std::vector<Outgoing>& out) {
  const uint64_t abandoned_before = table_.abandoned();
  const ChunkVerdict v = table_.on_chunk(peer, c);
  if (v == ChunkVerdict::kAccepted) {
    stats_.frames_accepted += c.frames_size();
    if (sink_.chunk) sink_.chunk(c);
    return;
  }
  ++stats_.chunks_dropped;
  if (v == ChunkVerdict::kDuplicate) return;
  fault(std::string("chunk ") + to_string(v), peer,
        fmt::format("episode {} attempt {} chunk {}", c.episode_id(), c.attempt(), c.chunk_index()));
  if (v == ChunkVerdict::kOutOfOrder && table_.abandoned() == abandoned_before)
    spdlog::warn("episode {} reissued after a broken chunk stream", c.episode_id());
  // Tell the worker to stop wasting CFD time on an episode we will not accept.
  {
    wire::Envelope e;
    e.mutable_cancel()->set_lease_id(c.lease_id());
    send(out, peer, std::move(e), now_s);
  }
}

void MessageHandler::on_summary(const std::string& peer, const wire::EpisodeSummary& s, double now_s,
                                std::vector<Outgoing>& out) {
  std::optional<CompletedEpisode> done;
  const ChunkVerdict v = table_.on_summary(peer, s, &done);
  if (v != ChunkVerdict::kAccepted) {
    if (v != ChunkVerdict::kDuplicate)
      fault(std::string("summary ") + to_string(v), peer,
            fmt::format("episode {} attempt {}", s.episode_id(), s.attempt()));
    return;
  }
  ++stats_.episodes_accepted;
  if (auto it = records_.find(peer); it != records_.end()) ++it->second.episodes;
  if (sink_.episode) sink_.episode(std::move(*done));
}

void MessageHandler::on_weights_request(const std::string& peer, uint64_t version, double now_s,
                                        std::vector<Outgoing>& out) {
  const wire::Weights* wts = job_.weights(version);
  if (!wts) {
    send_error(out, peer, wire::Error::BAD_WEIGHTS, fmt::format("weights version {} not available", version),
               0, now_s);
    return;
  }
  wire::Envelope env;
  *env.mutable_weights() = *wts;
  ++stats_.weights_sent;
  send(out, peer, std::move(env), now_s);
}

void MessageHandler::tick(double now_s, std::vector<Outgoing>& out) {
  purge_dead_workers(now_s);
  expire_leases(now_s);
  report_abandoned();  // before poll, so a job that waits on an episode hears it will not come
  job_.poll(table_, now_s);
  publish_weights_if_new(now_s, out);
  dispatch_to_ready_workers(now_s, out);
  heartbeat_quiet_workers(now_s, out);
}

void MessageHandler::purge_dead_workers(double now_s) {
  for (auto& id : registry_.purge(now_s, dead_after_s_))
    lost(id, "silent for more than heartbeat_liveness intervals");
}

void MessageHandler::expire_leases(double now_s) {
  for (auto eid : table_.expire(now_s)) spdlog::warn("lease of episode {} expired; reissued", eid);
}

// New weights go to everyone at once, so a round's leases never wait on a fetch.
void MessageHandler::publish_weights_if_new(double now_s, std::vector<Outgoing>& out) {
  const uint64_t latest = job_.latest_weights_version();
  if (latest <= broadcast_version_) return;
  const wire::Weights* wts = job_.weights(latest);
  if (!wts) return;
  for (auto& [id, w] : registry_.all()) {
    if (w.weights_version >= latest) continue;
    wire::Envelope env;
    *env.mutable_weights() = *wts;
    ++stats_.weights_sent;
    send(out, id, std::move(env), now_s);
  }
  broadcast_version_ = latest;
}

void MessageHandler::dispatch_to_ready_workers(double now_s, std::vector<Outgoing>& out) {
  for (auto& id : registry_.ready_workers())
    if (!dispatch(id, now_s, out)) break;
}

void MessageHandler::heartbeat_quiet_workers(double now_s, std::vector<Outgoing>& out) {
  for (auto& [id, w] : registry_.all())
    if (now_s - w.last_sent_s >= heartbeat_s_) send(out, id, heartbeat(), now_s);
}

bool MessageHandler::dispatch(const std::string& id, double now_s, std::vector<Outgoing>& out) {
  WorkerEntry* w = registry_.find(id);
  if (!w || !w->ready) return true;
  auto lease = table_.issue(id, now_s, cfg_.network().lease_timeout_s());
  if (!lease) return false;
  w->ready = false;
  ++stats_.leases_issued;
  wire::Envelope env;
  *env.mutable_lease() = std::move(*lease);
  send(out, id, std::move(env), now_s);
  return true;
}

void MessageHandler::shutdown_all(const std::string& reason, std::vector<Outgoing>& out) {
  for (auto& [id, w] : registry_.all()) {
    wire::Envelope env;
    env.mutable_shutdown()->set_reason(reason);
    out.push_back({id, std::move(env)});
  }
}

}  // namespace fishrl
