#include "worker_daemon.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <google/protobuf/util/message_differencer.h>

#include <chrono>
#include <deque>
#include <mutex>
#include <random>
#include <thread>
#include <zmq.hpp>

#include "policy_cache.h"
#include "wire.h"
#include "worker_network.h"
#include "worker_status.h"

namespace fishrl {

using Clock = std::chrono::steady_clock;

std::string default_worker_id() {
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  return std::string(host) + ":" + std::to_string(getpid());
}

struct WorkerDaemon::Impl {
  WorkerOptions opt;
  NetworkPolicyFactory network;
  zmq::context_t ctx{1};
  std::unique_ptr<zmq::socket_t> sock;
  EnvelopeWriter writer;
  PolicyCache cache;
  std::mutex cache_mu;

  // Episode thread state.
  std::thread runner;
  std::atomic<bool> running{false}, cancel{false};
  std::atomic<bool> finished{false};  // set by the episode thread when it is done; taken by the I/O loop
  std::atomic<uint64_t> progress{0};
  uint64_t lease_id = 0;
  std::mutex out_mu;
  std::deque<wire::Envelope> outbox;  // from the episode thread, sent by the I/O thread
  std::optional<wire::Lease> waiting_for_weights;

  // The learner's settings; until its first heartbeat, NetworkConfig's defaults (proto/config.proto).
  NetworkConfig net;
  int64_t socket_max_bytes = 0;  // the MAXMSGSIZE the current socket was opened with
  bool answered = false;         // a learner heartbeat arrived since our last Hello
  std::chrono::milliseconds backoff{net.reconnect_min_ms()};
  std::string last_rejected;     // the settings last refused, so a bad learner is reported once, not per beat
  uint64_t too_large_lease = 0;  // the lease already failed for an oversized message
  WorkerCounters counters;
  Clock::time_point last_recv, last_send;

  void connect() {
    sock = std::make_unique<zmq::socket_t>(ctx, zmq::socket_type::dealer);
    sock->set(zmq::sockopt::routing_id, opt.id);
    sock->set(zmq::sockopt::linger, 0);  // shutdown must never hang on a dead learner
    socket_max_bytes = int64_t(net.max_message_bytes());
    sock->set(zmq::sockopt::maxmsgsize, socket_max_bytes);
    sock->set(zmq::sockopt::sndhwm, 10000);
    sock->connect(opt.endpoint);
    last_recv = Clock::now();
    answered = false;
    wire::Envelope env;
    auto* h = env.mutable_hello();
    h->set_worker_id(opt.id);
    char host[256] = {0};
    gethostname(host, sizeof(host) - 1);
    h->set_hostname(host);
    h->set_pid(uint32_t(getpid()));
    h->set_threads(1);
    h->set_build("fishrl 0.1.0");
    h->set_lease_id(running ? lease_id : 0);
    {
      std::lock_guard lk(cache_mu);
      h->set_weights_version(cache.newest());
    }
    send(std::move(env));
    // Ready waits for the learner's first heartbeat, so the worker asks for work only once it runs on the
    // run's settings (adopting another message size reopens the socket, which would lose a lease in flight).
  }

  void reconnect() {
    ++counters.reconnects;
    sock->close();
    connect();
  }

  // A learner heartbeat: the run's settings if it sends them (older learners do not), and the answer to
  // Hello.
  void on_learner_heartbeat(const wire::Heartbeat& hb) {
    if (hb.has_network() && adopt(worker_network(hb.network()))) return;  // a new socket: wait for its answer
    if (answered) return;
    answered = true;
    if (!running && !waiting_for_weights) send_ready();
  }

  // Uses the learner's settings `n` unless they break the config's rules; true if that took a new socket.
  bool adopt(const NetworkConfig& n) {
    if (google::protobuf::util::MessageDifferencer::Equals(n, net)) return false;
    if (const std::string why = check_worker_network(n); !why.empty()) {
      ++counters.settings_rejected;
      if (n.SerializeAsString() != last_rejected)
        spdlog::warn("learner sent network settings that break config.proto's rules; keeping {}: {}",
                     describe_worker_network(net), why);
      last_rejected = n.SerializeAsString();
      return false;
    }
    net = n;
    backoff = std::chrono::milliseconds(net.reconnect_min_ms());
    spdlog::info("learner's network settings: {}", describe_worker_network(net));
    // libzmq reads MAXMSGSIZE when a connection starts: only a new socket takes the learner's limit.
    if (socket_max_bytes != int64_t(net.max_message_bytes())) {
      spdlog::info("reconnecting to take the learner's network.max_message_bytes");
      reconnect();
      return true;
    }
    return false;
  }

  void send(wire::Envelope&& env) {
    const std::string payload = writer.encode(env);
    if (payload.size() > net.max_message_bytes()) return too_large(env, payload.size());
    zmq::message_t m(payload.data(), payload.size());
    if (!sock->send(m, zmq::send_flags::dontwait)) ++counters.send_drops;
    last_send = Clock::now();
  }

  // The learner's libzmq would drop the whole connection on such a message, and the lease would look lost:
  // instead it is not sent, and the lease it belongs to fails with an Error naming the limit.
  void too_large(const wire::Envelope& env, size_t bytes) {
    ++counters.too_large;
    const uint64_t lid = env.has_chunk()     ? env.chunk().lease_id()
                         : env.has_summary() ? env.summary().lease_id()
                                             : 0;
    if (lid && lid == too_large_lease) return;  // the rest of an episode already failed
    too_large_lease = lid;
    const std::string why = fmt::format(
        "a {} of {} bytes exceeds network.max_message_bytes {}: raise it, or lower network.chunk_frames",
        env.has_chunk()     ? "FrameChunk"
        : env.has_summary() ? "EpisodeSummary"
                            : "message",
        bytes, net.max_message_bytes());
    spdlog::error("lease {}: {}; the episode is stopped", lid, why);
    if (lid && running && lid == lease_id) cancel = true;
    send_error(wire::Error::MESSAGE_TOO_LARGE, why, lid);
  }
  void send_ready() {
    wire::Envelope env;
    env.mutable_ready();
    send(std::move(env));
  }
  void send_error(wire::Error::Code code, const std::string& msg, uint64_t lid) {
    wire::Envelope env;
    env.mutable_error()->set_code(code);
    env.mutable_error()->set_message(msg);
    env.mutable_error()->set_lease_id(lid);
    send(std::move(env));
  }

  void join_runner() {
    if (runner.joinable()) runner.join();
  }

  void start(const wire::Lease& lease, std::atomic<uint64_t>& done_counter) {
    join_runner();
    lease_id = lease.lease_id();
    cancel = false;
    progress = 0;
    running = true;
    runner = std::thread([this, lease, &done_counter] {
      RunnerHooks hooks;
      hooks.emit = [this](wire::Envelope&& e) {
        std::lock_guard lk(out_mu);
        outbox.push_back(std::move(e));
      };
      hooks.cancel = &cancel;
      hooks.progress = &progress;
      hooks.weights = [this](uint64_t v) -> const wire::Weights* {
        std::lock_guard lk(cache_mu);
        return cache.get(v);  // entries outlive the call: the cache keeps several versions
      };
      hooks.network = network;
      run_episode(lease, hooks);
      ++done_counter;
      running = false;
      finished = true;
    });
    // The learner counts a failed attempt against its episode only once the worker said it started it
    // (lease_table.h); a lease refused or never received is reissued freely.
    wire::Envelope ack;
    ack.mutable_heartbeat()->set_lease_id(lease_id);
    send(std::move(ack));
  }

  void flush_outbox() {
    std::deque<wire::Envelope> batch;
    {
      std::lock_guard lk(out_mu);
      batch.swap(outbox);
    }
    for (auto& e : batch) send(std::move(e));
  }
};

WorkerDaemon::WorkerDaemon(WorkerOptions opt, NetworkPolicyFactory network)
    : impl_(std::make_unique<Impl>()) {
  impl_->opt = std::move(opt);
  if (impl_->opt.id.empty()) impl_->opt.id = default_worker_id();
  impl_->network = std::move(network);
}

WorkerDaemon::~WorkerDaemon() {
  impl_->cancel = true;
  impl_->join_runner();
}

int WorkerDaemon::run() {
  Impl& m = *impl_;
  std::mt19937 jitter(std::random_device{}());
  spdlog::info("worker {} connecting to {}", m.opt.id, m.opt.endpoint);
  m.connect();
  auto next_status = Clock::now();
  WorkerCounters shown;
  auto status = [&] {
    m.counters.episodes = episodes_done_.load();
    std::lock_guard lk(m.cache_mu);
    return worker_status_line(m.opt.id, m.counters, m.running ? m.lease_id : 0, m.progress.load(),
                              m.cache.newest());
  };
  while (!stop_.load()) {
    // Settings may change with any heartbeat of the learner, so they are read each turn.
    const auto hb = std::chrono::milliseconds(m.net.heartbeat_interval_ms());
    const auto dead_after = silence_limit(m.net);
    zmq::pollitem_t items[] = {{m.sock->handle(), 0, ZMQ_POLLIN, 0}};
    try {
      zmq::poll(items, 1, std::chrono::milliseconds(5));
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
    }
    while (true) {
      zmq::message_t msg;
      zmq::recv_result_t r;
      try {
        r = m.sock->recv(msg, zmq::recv_flags::dontwait);
      } catch (const zmq::error_t& e) {
        if (e.num() == EINTR) break;
        throw;
      }
      if (!r) break;
      m.last_recv = Clock::now();
      m.backoff = std::chrono::milliseconds(m.net.reconnect_min_ms());
      wire::Envelope env;
      std::string detail;
      const DecodeStatus st = decode_envelope(msg.data(), msg.size(), &env, &detail);
      if (st != DecodeStatus::kOk) {
        ++m.counters.bad_messages;
        spdlog::warn("bad message from learner ({} bytes): {} {}", msg.size(), to_string(st), detail);
        m.send_error(st == DecodeStatus::kBadVersion ? wire::Error::BAD_PROTOCOL : wire::Error::BAD_MESSAGE,
                     std::string("worker rejected a message: ") + to_string(st), 0);
        continue;
      }
      switch (env.body_case()) {
        case wire::Envelope::kHeartbeat:
          m.on_learner_heartbeat(env.heartbeat());
          break;
        case wire::Envelope::kLease: {
          const auto& lease = env.lease();
          if (m.running || m.waiting_for_weights) {
            ++m.counters.leases_refused;
            m.send_error(wire::Error::BAD_LEASE, "worker is busy with lease " + std::to_string(m.lease_id),
                         lease.lease_id());
            break;
          }
          if (lease.lease_id() == 0 || !lease.has_spec() || lease.spec().episode_id() == 0) {
            ++m.counters.leases_refused;
            spdlog::warn("garbage lease (id {}): no spec or ids; answered with an Error", lease.lease_id());
            m.send_error(wire::Error::BAD_LEASE, "lease without spec, lease id or episode id",
                         lease.lease_id());
            m.send_ready();
            break;
          }
          const auto& pol = lease.spec().policy();
          bool have = true;
          if (pol.has_network()) {
            std::lock_guard lk(m.cache_mu);
            have = m.cache.get(pol.network().weights_version()) != nullptr;
          }
          if (have) {
            m.start(lease, episodes_done_);
          } else {
            m.waiting_for_weights = lease;
            wire::Envelope req;
            req.mutable_weights_request()->set_version(pol.network().weights_version());
            m.send(std::move(req));
          }
          break;
        }
        case wire::Envelope::kWeights: {
          std::string why;
          bool ok;
          {
            std::lock_guard lk(m.cache_mu);
            ok = m.cache.put(env.weights(), &why);
          }
          if (!ok) {
            ++m.counters.weights_rejected;
            spdlog::warn("rejected weights: {}", why);
            m.send_error(wire::Error::BAD_WEIGHTS, why, 0);
            break;
          }
          if (m.opt.on_weights) m.opt.on_weights(env.weights().version());
          wire::Envelope ack;
          ack.mutable_heartbeat()->set_weights_version(env.weights().version());
          ack.mutable_heartbeat()->set_lease_id(m.running ? m.lease_id : 0);
          m.send(std::move(ack));
          if (m.waiting_for_weights &&
              m.waiting_for_weights->spec().policy().network().weights_version() == env.weights().version()) {
            auto lease = std::move(*m.waiting_for_weights);
            m.waiting_for_weights.reset();
            m.start(lease, episodes_done_);
          }
          break;
        }
        case wire::Envelope::kCancel:
          if (m.running && env.cancel().lease_id() == m.lease_id) {
            spdlog::info("learner cancelled lease {}", m.lease_id);
            m.cancel = true;
          }
          break;
        case wire::Envelope::kShutdown:
          spdlog::info("learner says the run is over: {}", env.shutdown().reason());
          if (!m.opt.persist) {
            m.cancel = true;
            m.join_runner();
            spdlog::info("stopping: {}", status());
            return 0;
          }
          break;
        case wire::Envelope::kError: {
          const auto& e = env.error();
          if (e.code() == wire::Error::NOT_REGISTERED) {
            spdlog::info("learner does not know us ({}); saying hello again", e.message());
            m.reconnect();
          } else if (e.code() == wire::Error::BAD_WEIGHTS && m.waiting_for_weights) {
            spdlog::warn("learner cannot serve the weights our lease needs: {}", e.message());
            m.send_error(wire::Error::BAD_LEASE, "weights unavailable", m.waiting_for_weights->lease_id());
            m.waiting_for_weights.reset();
            m.send_ready();
          } else {
            spdlog::warn("learner error {}: {}", wire::Error::Code_Name(e.code()), e.message());
          }
          break;
        }
        default:
          spdlog::warn("unexpected message type {} from learner", int(env.body_case()));
      }
    }
    m.flush_outbox();
    if (m.finished.exchange(false)) {
      m.join_runner();
      m.flush_outbox();
      if (m.answered && !m.running && !m.waiting_for_weights) m.send_ready();
    }
    const auto now = Clock::now();
    if (now >= next_status) {
      // While an episode runs, or when a counter moved: an idle daemon waiting for a learner stays quiet.
      m.counters.episodes = episodes_done_.load();
      if (m.running || !(m.counters == shown)) spdlog::info("{}", status());
      shown = m.counters;
      next_status = now + std::chrono::milliseconds(int64_t(m.opt.status_every_s * 1000));
    }
    if (now - m.last_send >= hb) {
      wire::Envelope env;
      env.mutable_heartbeat()->set_lease_id(m.running ? m.lease_id : 0);
      env.mutable_heartbeat()->set_step(m.progress.load());
      {
        std::lock_guard lk(m.cache_mu);
        env.mutable_heartbeat()->set_weights_version(m.cache.newest());
      }
      m.send(std::move(env));
    }
    if (now - m.last_recv > dead_after) {
      // Paranoid Pirate: a new socket re-registers with a restarted learner; libzmq's reconnect would not.
      auto wait = m.backoff + std::chrono::milliseconds(jitter() % (m.backoff.count() / 4 + 1));
      spdlog::warn("learner silent for {} ms; reconnecting in {} ms",
                   std::chrono::duration_cast<std::chrono::milliseconds>(now - m.last_recv).count(),
                   wait.count());
      const auto until = Clock::now() + wait;
      while (Clock::now() < until && !stop_.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        m.flush_outbox();  // keep the episode thread from growing the queue without bound
      }
      m.backoff = std::min(m.backoff * 2, std::chrono::milliseconds(m.net.reconnect_max_ms()));
      m.reconnect();
    }
  }
  spdlog::info("stopping: {}", status());
  m.cancel = true;
  m.join_runner();
  return 0;
}

}  // namespace fishrl
