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
#include "lease_table.h"
#include "message_handler.h"
#include "wire.h"
#include "worker_registry.h"

namespace fishrl {

namespace fs = std::filesystem;

struct LearnerDaemon::Impl {
  RunConfig cfg;
  std::string run_dir;
  std::unique_ptr<Job> job;
  zmq::context_t ctx{1};
  zmq::socket_t router{ctx, zmq::socket_type::router};
  mutable std::mutex ep_mu;
  std::string endpoint;
  std::unique_ptr<CaptureWriter> capture;
  std::ofstream episodes_csv;
  EnvelopeWriter writer;
  uint64_t send_failures = 0;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();

  double now() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }

  void send_all(std::vector<Outgoing>& out) {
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

  void write_episode_row(const CompletedEpisode& ep) {
    const auto& s = ep.summary;
    // The return is recomputed from the accepted frames, so a replay checks data, not a copied number.
    double ret = 0;
    for (auto& c : ep.chunks)
      for (auto& f : c.frames()) ret += f.reward();
    episodes_csv << s.episode_id() << ',' << s.attempt() << ',' << ep.worker << ',' << ep.spec.tag() << ','
                 << s.steps() << ',' << ret << ',' << s.episode_return() << ',' << int(s.terminated()) << ','
                 << int(s.truncated()) << ',' << s.early_stop() << ',' << s.wall_s();
    // The episode's physics (empty for environments without it): the training curves' C_T and eta.
    for (const char* k : {"ct", "cl", "cp", "eta", "st"}) {
      episodes_csv << ',';
      if (auto it = s.metrics().find(k); it != s.metrics().end()) episodes_csv << it->second;
    }
    episodes_csv << '\n';
    episodes_csv.flush();
  }
};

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
  const auto& net = m.cfg.network();
  // Bound before anything is written: a learner that cannot bind leaves no run behind, so the same run dir
  // can be tried again on another port (the run-dir rule refuses one that holds a run).
  m.router.set(zmq::sockopt::router_mandatory, 1);  // sends to vanished peers fail loudly
  m.router.set(zmq::sockopt::router_handover, 1);   // a restarted worker with the same id takes over
  m.router.set(zmq::sockopt::linger, 2000);         // give Shutdown messages a moment on exit, never hang
  m.router.set(zmq::sockopt::maxmsgsize, int64_t(net.max_message_bytes()));  // oversized -> peer dropped
  m.router.set(zmq::sockopt::rcvhwm, 100000);
  m.router.set(zmq::sockopt::sndhwm, 10000);
  try {
    m.router.bind(net.bind());
  } catch (const zmq::error_t& e) {
    throw std::runtime_error("cannot bind " + net.bind() + ": " + e.what() +
                             " (another learner running? use --bind tcp://HOST:PORT)");
  }
  {
    std::lock_guard lk(m.ep_mu);
    m.endpoint = m.router.get(zmq::sockopt::last_endpoint);
  }
  std::error_code ec;
  fs::create_directories(m.run_dir, ec);
  if (ec) throw std::runtime_error("cannot create run directory " + m.run_dir + ": " + ec.message());
  {
    std::ofstream c(m.run_dir + "/config.pbtxt");
    c << config_to_text(m.cfg);
    if (!c) throw std::runtime_error("cannot write " + m.run_dir + "/config.pbtxt");
  }
  const bool new_csv = !fs::exists(m.run_dir + "/episodes.csv");
  m.episodes_csv.open(m.run_dir + "/episodes.csv", std::ios::app);
  m.episodes_csv << std::setprecision(10);
  if (new_csv)
    m.episodes_csv << "episode_id,attempt,worker,tag,steps,return,reported_return,terminated,truncated,early_"
                      "stop,wall_s,ct,cl,cp,eta,st\n";
  if (m.cfg.learner().capture()) {
    m.capture = std::make_unique<CaptureWriter>(m.run_dir + "/capture.fishrec");
    if (m.capture->records() == 0) {
      capture::Record h;
      h.mutable_header()->set_format_version(1);
      h.mutable_header()->set_run_name(m.cfg.name());
      h.mutable_header()->set_config_text(config_to_text(m.cfg));
      h.mutable_header()->set_created_unix_s(double(std::time(nullptr)));
      m.capture->append(h);
    }
  }

  spdlog::info("learner '{}' job {} listening on {}; run dir {}", m.cfg.name(), m.job->name(), m.endpoint,
               m.run_dir);

  WorkerRegistry registry(net.max_workers());
  LeaseTable table(m.cfg.learner().max_episode_attempts());
  if (m.capture) table.start_ids_after(m.capture->max_episode_id());
  // Microseconds of wall time: above every lease id a learner started earlier issued (it issues far fewer
  // than one a microsecond), with no state to keep.
  table.start_lease_ids_after(uint64_t(std::chrono::duration_cast<std::chrono::microseconds>(
                                           std::chrono::system_clock::now().time_since_epoch())
                                           .count()));
  AcceptSink sink;
  sink.chunk = [&](const wire::FrameChunk& c) {
    if (m.capture) {
      capture::Record r;
      *r.mutable_chunk() = c;
      m.capture->append(r);
    }
  };
  sink.episode = [&](CompletedEpisode&& ep) {
    if (m.capture) {
      capture::Record r;
      *r.mutable_spec() = ep.spec;
      m.capture->append(r);
      capture::Record s;
      *s.mutable_summary() = ep.summary;
      m.capture->append(s);
    }
    m.write_episode_row(ep);
    m.job->on_episode(std::move(ep));
  };
  MessageHandler handler(m.cfg, registry, table, *m.job, sink);

  std::vector<Outgoing> out;
  double next_tick = 0, next_status = 5;
  const double tick_s = std::min(0.05, net.heartbeat_interval_ms() / 4000.0);
  int exit_code = 0;
  std::string stop_reason = "job done";
  while (true) {
    if (stop_.load()) {
      stop_reason = "stopped by signal";
      break;
    }
    zmq::pollitem_t items[] = {{m.router.handle(), 0, ZMQ_POLLIN, 0}};
    try {
      zmq::poll(items, 1, std::chrono::milliseconds(int(tick_s * 1000) + 1));
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
    }
    // Drain what arrived, bounded so timers still run under a flood.
    for (int n = 0; n < 10000; ++n) {
      std::vector<zmq::message_t> parts;
      zmq::recv_result_t r;
      try {
        r = zmq::recv_multipart(m.router, std::back_inserter(parts), zmq::recv_flags::dontwait);
      } catch (const zmq::error_t& e) {
        if (e.num() == EINTR) break;
        throw;
      }
      if (!r) break;
      const std::string peer = parts[0].to_string();
      if (parts.size() != 2) {
        handler.handle(peer, nullptr, 0, m.now(), out);  // counted as an empty/bad message
        continue;
      }
      handler.handle(peer, parts[1].data(), parts[1].size(), m.now(), out);
      if (out.size() > 256) m.send_all(out);
    }
    const double now = m.now();
    if (now >= next_tick) {
      handler.tick(now, out);
      next_tick = now + tick_s;
    }
    m.send_all(out);
    if (now >= next_status) {
      const auto& st = handler.stats();
      spdlog::info("{} | workers {} leased {} queued {} reissued {}{} | bad msgs {}{}{}{}",
                   m.job->status(now), registry.size(), table.in_flight(), table.queued(), table.reissued(),
                   abandoned_note(table.abandoned()), st.bad_messages, count_note("lost", st.workers_lost),
                   count_note("chunks dropped", st.chunks_dropped),
                   count_note("send failures", m.send_failures));
      next_status = now + 5;
    }
    if (const std::string f = m.job->failure(); !f.empty()) {
      spdlog::error("job {} failed: {}", m.job->name(), f);
      stop_reason = "job failed: " + f;
      exit_code = 1;
      break;
    }
    if (m.job->done()) break;
  }
  m.job->on_shutdown();
  if (m.capture) m.capture->sync();
  handler.shutdown_all(stop_reason, out);
  m.send_all(out);
  const auto& st = handler.stats();
  spdlog::info(
      "learner done ({}): {} episodes, {} frames accepted, {} episodes abandoned, {} chunks dropped, {} bad "
      "messages, {} workers lost, {} leases issued, {} reissued, {} weights sent, {} send failures",
      stop_reason, st.episodes_accepted, st.frames_accepted, st.episodes_abandoned, st.chunks_dropped,
      st.bad_messages, st.workers_lost, st.leases_issued, table.reissued(), st.weights_sent, m.send_failures);
  spdlog::info("{}", m.job->status(m.now()));
  m.router.close();
  return exit_code;
}

}  // namespace fishrl
