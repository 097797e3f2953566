#include "worker_daemon.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <deque>
#include <mutex>
#include <random>
#include <thread>
#include <zmq.hpp>

#include "policy_cache.h"
#include "wire.h"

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

  Clock::time_point last_recv, last_send;
  uint64_t send_drops = 0;

  void connect() {
    sock = std::make_unique<zmq::socket_t>(ctx, zmq::socket_type::dealer);
    sock->set(zmq::sockopt::routing_id, opt.id);
    sock->set(zmq::sockopt::linger, 0);  // shutdown must never hang on a dead learner
    sock->set(zmq::sockopt::maxmsgsize, opt.max_message_bytes);
    sock->set(zmq::sockopt::sndhwm, 10000);
    sock->connect(opt.endpoint);
    last_recv = Clock::now();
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
    if (!running && !waiting_for_weights) send_ready();
  }

  void send(wire::Envelope&& env) {
    const std::string payload = writer.encode(env);
    zmq::message_t m(payload.data(), payload.size());
    if (!sock->send(m, zmq::send_flags::dontwait)) ++send_drops;
    last_send = Clock::now();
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
  const auto hb = std::chrono::milliseconds(m.opt.heartbeat_interval_ms);
  const auto dead_after = hb * m.opt.heartbeat_liveness;
  auto backoff = std::chrono::milliseconds(m.opt.reconnect_min_ms);
  std::mt19937 jitter(std::random_device{}());
  spdlog::info("worker {} connecting to {}", m.opt.id, m.opt.endpoint);
  m.connect();
  while (!stop_.load()) {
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
      backoff = std::chrono::milliseconds(m.opt.reconnect_min_ms);
      wire::Envelope env;
      std::string detail;
      const DecodeStatus st = decode_envelope(msg.data(), msg.size(), &env, &detail);
      if (st != DecodeStatus::kOk) {
        spdlog::warn("bad message from learner ({} bytes): {} {}", msg.size(), to_string(st), detail);
        m.send_error(st == DecodeStatus::kBadVersion ? wire::Error::BAD_PROTOCOL : wire::Error::BAD_MESSAGE,
                     std::string("worker rejected a message: ") + to_string(st), 0);
        continue;
      }
      switch (env.body_case()) {
        case wire::Envelope::kHeartbeat:
          break;
        case wire::Envelope::kLease: {
          const auto& lease = env.lease();
          if (m.running || m.waiting_for_weights) {
            m.send_error(wire::Error::BAD_LEASE, "worker is busy with lease " + std::to_string(m.lease_id),
                         lease.lease_id());
            break;
          }
          if (lease.lease_id() == 0 || !lease.has_spec() || lease.spec().episode_id() == 0) {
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
            return 0;
          }
          break;
        case wire::Envelope::kError: {
          const auto& e = env.error();
          if (e.code() == wire::Error::NOT_REGISTERED) {
            spdlog::info("learner does not know us ({}); saying hello again", e.message());
            m.connect();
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
      if (!m.running && !m.waiting_for_weights) m.send_ready();
    }
    const auto now = Clock::now();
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
      auto wait = backoff + std::chrono::milliseconds(jitter() % (backoff.count() / 4 + 1));
      spdlog::warn("learner silent for {} ms; reconnecting in {} ms",
                   std::chrono::duration_cast<std::chrono::milliseconds>(now - m.last_recv).count(),
                   wait.count());
      const auto until = Clock::now() + wait;
      while (Clock::now() < until && !stop_.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        m.flush_outbox();  // keep the episode thread from growing the queue without bound
      }
      backoff = std::min(backoff * 2, std::chrono::milliseconds(m.opt.reconnect_max_ms));
      m.sock->close();
      m.connect();
    }
  }
  spdlog::info("worker {} stopping ({} episodes run)", m.opt.id, episodes_done_.load());
  m.cancel = true;
  m.join_runner();
  return 0;
}

}  // namespace fishrl
