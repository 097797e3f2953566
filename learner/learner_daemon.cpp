#include "learner_daemon.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "capture.h"
#include "config_load.h"
#include "curve_auth.h"
#include "curve_socket.h"
#include "episode_tables.h"
#include "lease_table.h"
#include "message_handler.h"
#include "status_file.h"
#include "wire.h"
#include "worker_registry.h"

namespace fishrl {

namespace fs = std::filesystem;

// The queue side of the Paranoid Pirate pattern (ZeroMQ guide): one ROUTER socket; each turn of the loop
// polls it, hands every message to the handler, runs the timers (purge, heartbeats, work, weights:
// MessageHandler:: tick), sends, reports, and asks whether to stop.
struct LearnerDaemon::Impl {
  RunConfig cfg;
  std::string run_dir;
  std::unique_ptr<Job> job;
  zmq::context_t ctx{1};
  zmq::socket_t router{ctx, zmq::socket_type::router};
  mutable std::mutex ep_mu;
  std::string endpoint;
  std::unique_ptr<CaptureWriter> capture;
  std::unique_ptr<EpisodeTables> tables;  // arrivals.csv and episodes.csv
  EnvelopeWriter writer;
  uint64_t send_failures = 0;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  // The service, built once the socket is bound and the run directory written.
  std::unique_ptr<WorkerRegistry> registry;
  std::unique_ptr<LeaseTable> table;
  std::unique_ptr<MessageHandler> handler;
  std::vector<Outgoing> out;
  double tick_s = 0.05, next_tick = 0, next_status = 5;
  // CURVE (network.curve): the ZAP handler and the handshake monitor, polled with the ROUTER.
  std::unique_ptr<ZapHandler> zap;
  std::unique_ptr<HandshakeMonitor> monitor;
  // The longest turn of the loop (from one poll to the next: the time no message is read and no heartbeat
  // sent) and what the job was doing then; a turn beyond one heartbeat interval is logged as it happens.
  double longest_turn_s = 0, turn_start_s = 0, slow_turn_logged_s = -1e9;
  std::string longest_turn_during;

  double now() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }

  void bind();
  void prepare_run_dir();
  void open_service();
  void poll_once();
  void drain_messages();
  void on_message(std::vector<zmq::message_t>& parts);
  void tick_if_due(double now_s);
  void status_if_due(double now_s);
  void end_turn();
  void write_status(double now_s);
  void enable_curve();
  void shut_down(const std::string& reason);

  // Sends (and clears) what the handler queued in `out`.
  void send_all() {
    for (auto& o : out) {
      const std::string payload = writer.encode(o.env);
      try {
        zmq::message_t id(o.to.data(), o.to.size());
        zmq::message_t body(payload.data(), payload.size());
        // dontwait: a worker that stopped reading must not stall the learner; ROUTER_MANDATORY makes a
        // vanished or full peer an error we count instead of a silent drop.
        if (!router.send(id, zmq::send_flags::sndmore | zmq::send_flags::dontwait) ||
            !router.send(body, zmq::send_flags::dontwait))
          ++send_failures;
      } catch (const zmq::error_t& e) {
        ++send_failures;  // EHOSTUNREACH: the peer is gone; the heartbeat timeout will purge it
      }
    }
    out.clear();
  }
};

// Bound before anything is written: a learner that cannot bind leaves no run behind, so the same run dir can
// be tried again on another port (the run-dir rule refuses one that holds a run).
void LearnerDaemon::Impl::bind() {
  const auto& net = cfg.network();
  router.set(zmq::sockopt::router_mandatory, 1);  // sends to vanished peers fail loudly
  router.set(zmq::sockopt::router_handover, 1);   // a restarted worker with the same id takes over
  router.set(zmq::sockopt::linger, 2000);         // give Shutdown messages a moment on exit, never hang
  router.set(zmq::sockopt::maxmsgsize, int64_t(net.max_message_bytes()));  // oversized -> peer dropped
  router.set(zmq::sockopt::rcvhwm, 100000);
  router.set(zmq::sockopt::sndhwm, 10000);
  // The resolved config.pbtxt writes an empty curve {} for a run without it: off unless a file is named.
  if (!net.curve().secret_key_file().empty() || !net.curve().allowed_keys_file().empty()) enable_curve();
  try {
    router.bind(net.bind());
  } catch (const zmq::error_t& e) {
    throw std::runtime_error("cannot bind " + net.bind() + ": " + e.what() +
                             " (another learner running? use --bind tcp://HOST:PORT)");
  }
  std::lock_guard lk(ep_mu);
  endpoint = router.get(zmq::sockopt::last_endpoint);
}

// The ZAP handler is bound before the ROUTER: libzmq lets every CURVE client with the server key in while no
// handler answers (tests/unit/test_curve_auth.cpp). Key paths become absolute, so the run's config.pbtxt
// still finds them when --resume runs from another directory.
void LearnerDaemon::Impl::enable_curve() {
  auto* c = cfg.mutable_network()->mutable_curve();
  if (c->secret_key_file().empty() || c->allowed_keys_file().empty())
    throw ConfigError("network.curve needs secret_key_file (fishrl-keys gen) and allowed_keys_file");
  c->set_secret_key_file(fs::absolute(c->secret_key_file()).string());
  c->set_allowed_keys_file(fs::absolute(c->allowed_keys_file()).string());
  CurveKeyPair key;
  std::map<std::string, std::string> allowed;
  try {  // a missing or bad key file is the user's to fix (exit 2, no restart loop)
    key = load_curve_key_pair(c->secret_key_file());
    allowed = load_allowed_curve_keys(c->allowed_keys_file());
  } catch (const std::exception& e) {
    throw ConfigError(std::string("network.curve: ") + e.what());
  }
  const size_t n = allowed.size();
  zap = std::make_unique<ZapHandler>(ctx, std::move(allowed));
  monitor = std::make_unique<HandshakeMonitor>(ctx, router);
  make_curve_server(router, key);
  spdlog::info("CURVE on: learner key {} ({}), {} allowed workers ({})", key.public_z85, c->secret_key_file(),
               n, c->allowed_keys_file());
}

// config.pbtxt (the resolved config), arrivals.csv and episodes.csv (appended: episode_tables.h) and, with
// learner.capture, capture.fishrec.
void LearnerDaemon::Impl::prepare_run_dir() {
  std::error_code ec;
  fs::create_directories(run_dir, ec);
  if (ec) throw std::runtime_error("cannot create run directory " + run_dir + ": " + ec.message());
  {
    std::ofstream c(run_dir + "/config.pbtxt");
    c << config_to_text(cfg);
    if (!c) throw std::runtime_error("cannot write " + run_dir + "/config.pbtxt");
  }
  tables = std::make_unique<EpisodeTables>(run_dir);
  if (cfg.learner().capture()) {
    capture = std::make_unique<CaptureWriter>(run_dir + "/capture.fishrec");
    if (capture->records() == 0) {
      capture::Record h;
      h.mutable_header()->set_format_version(1);
      h.mutable_header()->set_run_name(cfg.name());
      h.mutable_header()->set_config_text(config_to_text(cfg));
      h.mutable_header()->set_created_unix_s(double(std::time(nullptr)));
      capture->append(h);
    }
  }
}

// The registry, the lease table and the handler, with accepted data going to the capture, episodes.csv and
// the job, in that order.
void LearnerDaemon::Impl::open_service() {
  const auto& net = cfg.network();
  registry = std::make_unique<WorkerRegistry>(net.max_workers());
  table = std::make_unique<LeaseTable>(cfg.learner().max_episode_attempts());
  if (capture) table->start_ids_after(capture->max_episode_id());
  // Microseconds of wall time: above every lease id a learner started earlier issued (it issues far fewer
  // than one a microsecond), with no state to keep.
  table->start_lease_ids_after(uint64_t(std::chrono::duration_cast<std::chrono::microseconds>(
                                            std::chrono::system_clock::now().time_since_epoch())
                                            .count()));
  AcceptSink sink;
  sink.chunk = [this](const wire::FrameChunk& c) {
    if (capture) {
      capture::Record r;
      *r.mutable_chunk() = c;
      capture->append(r);
    }
  };
  sink.episode = [this](CompletedEpisode&& ep) {
    if (capture) {
      capture::Record r;
      *r.mutable_spec() = ep.spec;
      capture->append(r);
      capture::Record s;
      *s.mutable_summary() = ep.summary;
      capture->append(s);
    }
    tables->accept(ep);
    job->on_episode(std::move(ep));
  };
  handler = std::make_unique<MessageHandler>(cfg, *registry, *table, *job, sink);
  tick_s = std::min(0.05, net.heartbeat_interval_ms() / 4000.0);
}

// Waits up to one tick for a message; a signal only cuts the wait short.
void LearnerDaemon::Impl::poll_once() {
  zmq::pollitem_t items[3] = {{router.handle(), 0, ZMQ_POLLIN, 0}};
  int n = 1;
  if (zap) items[n++] = {zap->socket().handle(), 0, ZMQ_POLLIN, 0};
  if (monitor) items[n++] = {monitor->socket().handle(), 0, ZMQ_POLLIN, 0};
  try {
    zmq::poll(items, n, std::chrono::milliseconds(int(tick_s * 1000) + 1));
  } catch (const zmq::error_t& e) {
    if (e.num() != EINTR) throw;
  }
  turn_start_s = now();
  if (zap) zap->handle();
  if (monitor) monitor->handle();
}

void LearnerDaemon::Impl::end_turn() {
  const double t = now(), turn = t - turn_start_s;
  if (turn > longest_turn_s) longest_turn_s = turn, longest_turn_during = job->progress(t).stage;
  const double hb = cfg.network().heartbeat_interval_ms() / 1000.0;
  if (turn > hb && t - slow_turn_logged_s > 60) {
    slow_turn_logged_s = t;
    spdlog::warn(
        "the learner's loop was busy {:.2f} s in one turn ({}), more than a heartbeat interval ({:.2f} s)",
        turn, job->progress(t).stage, hb);
  }
}

// Everything that arrived, bounded so the timers still run under a flood.
void LearnerDaemon::Impl::drain_messages() {
  for (int n = 0; n < 10000; ++n) {
    std::vector<zmq::message_t> parts;
    zmq::recv_result_t r;
    try {
      r = zmq::recv_multipart(router, std::back_inserter(parts), zmq::recv_flags::dontwait);
    } catch (const zmq::error_t& e) {
      if (e.num() == EINTR) break;
      throw;
    }
    if (!r) break;
    on_message(parts);
  }
}

// One message: [routing id, envelope]; any other frame count is counted as an empty, bad message. Replies
// go out in batches of 256 while a flood is drained, so they do not pile up until the end of the turn.
void LearnerDaemon::Impl::on_message(std::vector<zmq::message_t>& parts) {
  const std::string peer = parts[0].to_string();
  if (parts.size() != 2) {
    handler->handle(peer, nullptr, 0, now(), out);
    return;
  }
  handler->handle(peer, parts[1].data(), parts[1].size(), now(), out);
  if (out.size() > 256) send_all();
}

void LearnerDaemon::Impl::tick_if_due(double now_s) {
  if (now_s < next_tick) return;
  handler->tick(now_s, out);
  next_tick = now_s + tick_s;
  // After the tick: it resolves abandoned episodes, which may free the rows held behind them.
  if (tables->held()) tables->release_before(table->first_unresolved_episode());
}

// Every 5 s: the job's status line and the service's counts.
void LearnerDaemon::Impl::status_if_due(double now_s) {
  if (now_s < next_status) return;
  const auto& st = handler->stats();
  spdlog::info("{} | workers {} leased {} queued {} reissued {}{} | bad msgs {}{}{}{}", job->status(now_s),
               registry->size(), table->in_flight(), table->queued(), table->reissued(),
               abandoned_note(table->abandoned()), st.bad_messages, count_note("lost", st.workers_lost),
               count_note("chunks dropped", st.chunks_dropped), count_note("send failures", send_failures));
  write_status(now_s);
  next_status = now_s + 5;
}

void LearnerDaemon::Impl::write_status(double now_s) {
  const auto& st = handler->stats();
  RunStatus s;
  s.run = cfg.name(), s.job = job->name();
  const JobProgress p = job->progress(now_s);
  s.stage = p.stage, s.progress = p.fraction, s.eta_s = p.eta_s;
  s.line = job->status(now_s);
  s.uptime_s = now_s;
  s.frames_per_s = now_s > 0 ? double(st.frames_accepted) / now_s : 0;
  s.episodes_accepted = st.episodes_accepted, s.frames_accepted = st.frames_accepted;
  s.episodes_abandoned = st.episodes_abandoned;
  s.leases_in_flight = table->in_flight(), s.leases_queued = table->queued(), s.reissued = table->reissued();
  s.workers_lost = st.workers_lost, s.bad_messages = st.bad_messages, s.chunks_dropped = st.chunks_dropped;
  s.send_failures = send_failures;
  s.longest_loop_gap_s = longest_turn_s;
  for (const auto& [id, r] : handler->worker_records()) {
    WorkerStatus w;
    w.id = printable_peer(id), w.host = r.host, w.pid = r.pid, w.episodes = r.episodes, w.lost = r.lost;
    w.reissued = r.reissued;
    const WorkerEntry* e = registry->find(id);
    w.connected = e != nullptr;
    w.busy = table->lease_of(id).has_value();
    w.last_seen_s_ago = e ? now_s - e->last_seen_s : -1;
    s.workers.push_back(std::move(w));
  }
  if (!write_status_file(run_dir + "/status.json", s))
    spdlog::warn("cannot write {}/status.json (disk full? permissions?)", run_dir);
}

// The job saves what must survive, the capture reaches the disk, every worker hears why the run ended.
void LearnerDaemon::Impl::shut_down(const std::string& reason) {
  job->on_shutdown();
  tables->release_all();
  if (capture) capture->sync();
  handler->shutdown_all(reason, out);
  send_all();
  const auto& st = handler->stats();
  spdlog::info(
      "learner done ({}): {} episodes, {} frames accepted, {} episodes abandoned, {} chunks dropped, {} bad "
      "messages, {} workers lost, {} leases issued, {} reissued, {} weights sent, {} send failures",
      reason, st.episodes_accepted, st.frames_accepted, st.episodes_abandoned, st.chunks_dropped,
      st.bad_messages, st.workers_lost, st.leases_issued, table->reissued(), st.weights_sent, send_failures);
  spdlog::info("{}", job->status(now()));
  spdlog::info("longest loop turn {:.3f} s (during {}); heartbeat interval {:.3f} s", longest_turn_s,
               longest_turn_during.empty() ? "-" : longest_turn_during,
               cfg.network().heartbeat_interval_ms() / 1000.0);
  write_status(now());
  router.close();
}

LearnerDaemon::LearnerDaemon(RunConfig cfg, std::string run_dir, std::unique_ptr<Job> job)
    : impl_(std::make_unique<Impl>()) {
  impl_->cfg = std::move(cfg);
  impl_->run_dir = std::move(run_dir);
  impl_->job = std::move(job);
}

LearnerDaemon::~LearnerDaemon() = default;

std::string LearnerDaemon::endpoint() const {
  std::lock_guard lk(impl_->ep_mu);
  return impl_->endpoint;
}

int LearnerDaemon::run() {
  Impl& m = *impl_;
  m.bind();
  m.prepare_run_dir();
  spdlog::info("learner '{}' job {} listening on {}; run dir {}", m.cfg.name(), m.job->name(), m.endpoint,
               m.run_dir);
  m.open_service();

  int exit_code = 0;
  std::string stop_reason = "job done";
  while (true) {
    if (stop_.load()) {
      stop_reason = "stopped by signal";
      break;
    }
    m.poll_once();
    m.drain_messages();
    const double now = m.now();
    m.tick_if_due(now);
    m.send_all();
    m.status_if_due(now);
    m.end_turn();
    if (const std::string f = m.job->failure(); !f.empty()) {
      spdlog::error("job {} failed: {}", m.job->name(), f);
      stop_reason = "job failed: " + f;
      exit_code = 1;
      break;
    }
    if (m.job->done()) break;
  }
  m.shut_down(stop_reason);
  return exit_code;
}

}  // namespace fishrl
