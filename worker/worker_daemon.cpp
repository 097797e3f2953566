#include "worker_daemon.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <google/protobuf/util/message_differencer.h>

#include <chrono>
#include <deque>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <zmq.hpp>

#include "curve_socket.h"
#include "policy_cache.h"
#include "wire.h"
#include "worker_network.h"
#include "worker_status.h"

namespace fishrl {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

std::string default_worker_id() {
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  return std::string(host) + ":" + std::to_string(getpid());
}

// The worker's state is two things, because an episode keeps running while the link is rebuilt:
//   link: Connecting (Hello sent, no learner heartbeat yet) -> Connected; a silent learner -> BackingOff ->
//         Connecting on a new socket.
//   work: Idle -> AwaitingWeights (a lease whose weights were requested) -> RunningEpisode -> Idle.
// Ready is sent only when Connected and Idle.
enum class Link { Connecting, Connected, BackingOff };
enum class Work { Idle, AwaitingWeights, RunningEpisode };

struct WorkerDaemon::Impl {
  Impl(WorkerOptions o, NetworkPolicyFactory n, const std::atomic<bool>& s)
      : opt(std::move(o)), network(std::move(n)), stop(s) {}

  WorkerOptions opt;
  NetworkPolicyFactory network;
  const std::atomic<bool>& stop;
  zmq::context_t ctx{1};
  std::unique_ptr<zmq::socket_t> sock;
  EnvelopeWriter writer;
  PolicyCache cache;
  std::mutex cache_mu;
  Link link = Link::Connecting;

  // Episode thread state. `running` is the episode thread's own word on RunningEpisode: it clears it when
  // the episode ends, before the I/O thread joins it.
  std::thread runner;
  std::atomic<bool> running{false}, cancel{false};
  std::atomic<bool> finished{false};  // set by the episode thread when it is done; taken by the I/O loop
  std::atomic<uint64_t> progress{0};
  std::atomic<uint64_t> episodes_done{0};
  uint64_t lease_id = 0;
  std::mutex out_mu;
  std::deque<wire::Envelope> outbox;  // from the episode thread, sent by the I/O thread
  std::optional<wire::Lease> waiting_for_weights;

  // The learner's settings; until its first heartbeat, NetworkConfig's defaults (proto/config.proto).
  NetworkConfig net;
  int64_t socket_max_bytes = 0;  // the MAXMSGSIZE the current socket was opened with
  milliseconds backoff{net.reconnect_min_ms()};
  std::mt19937 jitter{std::random_device{}()};
  std::string last_rejected;     // the settings last refused, so a bad learner is reported once, not per beat
  uint64_t too_large_lease = 0;  // the lease already failed for an oversized message
  WorkerCounters counters;
  WorkerCounters shown;  // the counters of the last status line
  Clock::time_point last_recv, last_send, next_status;

  Work work() const {
    return running ? Work::RunningEpisode : waiting_for_weights ? Work::AwaitingWeights : Work::Idle;
  }
  uint64_t running_lease() const { return running ? lease_id : 0; }  // 0: none

  // --- The link: connect, reconnect, adopt the learner's settings -------------------------------------

  void connect() {
    sock = std::make_unique<zmq::socket_t>(ctx, zmq::socket_type::dealer);
    if (opt.curve_key) make_curve_client(*sock, *opt.curve_key, opt.curve_server_key);
    sock->set(zmq::sockopt::routing_id, opt.id);
    sock->set(zmq::sockopt::linger, 0);  // shutdown must never hang on a dead learner
    socket_max_bytes = int64_t(net.max_message_bytes());
    sock->set(zmq::sockopt::maxmsgsize, socket_max_bytes);
    sock->set(zmq::sockopt::sndhwm, 10000);
    sock->connect(opt.endpoint);
    last_recv = Clock::now();
    link = Link::Connecting;
    wire::Envelope env;
    auto* h = env.mutable_hello();
    h->set_worker_id(opt.id);
    char host[256] = {0};
    gethostname(host, sizeof(host) - 1);
    h->set_hostname(host);
    h->set_pid(uint32_t(getpid()));
    h->set_threads(1);
    h->set_build("fishrl 0.1.0");
    h->set_lease_id(running_lease());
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

  // Paranoid Pirate: a new socket re-registers with a restarted learner; libzmq's reconnect would not. The
  // wait doubles up to reconnect_max_ms while the learner stays silent (any message resets it).
  void reconnect_if_silent(Clock::time_point now, milliseconds dead_after) {
    if (now - last_recv <= dead_after) return;
    // Never answered: a wrong address, or a learner with network.curve that refused this worker's handshake.
    const char* hint = link != Link::Connecting ? ""
                       : opt.curve_key ? " (never answered: check the address, and that the learner allows "
                                         "this worker's public key and --server-key is its key)"
                                       : " (never answered: check the address; a learner with network.curve "
                                         "needs --server-key and --key)";
    link = Link::BackingOff;
    auto wait = backoff + milliseconds(jitter() % (backoff.count() / 4 + 1));
    spdlog::warn("learner silent for {} ms; reconnecting in {} ms{}",
                 std::chrono::duration_cast<milliseconds>(now - last_recv).count(), wait.count(), hint);
    const auto until = Clock::now() + wait;
    while (Clock::now() < until && !stop.load()) {
      std::this_thread::sleep_for(milliseconds(20));
      flush_outbox();  // keep the episode thread from growing the queue without bound
    }
    backoff = std::min(backoff * 2, milliseconds(net.reconnect_max_ms()));
    reconnect();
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
    backoff = milliseconds(net.reconnect_min_ms());
    spdlog::info("learner's network settings: {}", describe_worker_network(net));
    // libzmq reads MAXMSGSIZE when a connection starts: only a new socket takes the learner's limit.
    if (socket_max_bytes != int64_t(net.max_message_bytes())) {
      spdlog::info("reconnecting to take the learner's network.max_message_bytes");
      reconnect();
      return true;
    }
    return false;
  }

  // --- Sending --------------------------------------------------------------------------------------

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

  // The beat says what the worker holds: its lease (0: none), the episode's step, its newest weights.
  void heartbeat_if_due(Clock::time_point now, milliseconds interval) {
    if (now - last_send < interval) return;
    wire::Envelope env;
    env.mutable_heartbeat()->set_lease_id(running_lease());
    env.mutable_heartbeat()->set_step(progress.load());
    {
      std::lock_guard lk(cache_mu);
      env.mutable_heartbeat()->set_weights_version(cache.newest());
    }
    send(std::move(env));
  }

  // --- Receiving: one handler per message type --------------------------------------------------------

  // Every message waiting on the socket; false once one of them ends the run.
  bool receive_all() {
    while (true) {
      zmq::message_t msg;
      zmq::recv_result_t r;
      try {
        r = sock->recv(msg, zmq::recv_flags::dontwait);
      } catch (const zmq::error_t& e) {
        if (e.num() == EINTR) return true;
        throw;
      }
      if (!r) return true;
      last_recv = Clock::now();
      backoff = milliseconds(net.reconnect_min_ms());
      wire::Envelope env;
      std::string detail;
      const DecodeStatus st = decode_envelope(msg.data(), msg.size(), &env, &detail);
      if (st != DecodeStatus::kOk) {
        on_bad_message(msg.size(), st, detail);
        continue;
      }
      if (!on_message(env)) return false;
    }
  }

  bool on_message(const wire::Envelope& env) {
    switch (env.body_case()) {
      case wire::Envelope::kHeartbeat:
        on_learner_heartbeat(env.heartbeat());
        return true;
      case wire::Envelope::kLease:
        on_lease(env.lease());
        return true;
      case wire::Envelope::kWeights:
        on_weights(env.weights());
        return true;
      case wire::Envelope::kCancel:
        on_cancel(env.cancel());
        return true;
      case wire::Envelope::kShutdown:
        return on_shutdown(env.shutdown());
      case wire::Envelope::kError:
        on_error(env.error());
        return true;
      default:
        spdlog::warn("unexpected message type {} from learner", int(env.body_case()));
        return true;
    }
  }

  void on_bad_message(size_t bytes, DecodeStatus st, const std::string& detail) {
    ++counters.bad_messages;
    spdlog::warn("bad message from learner ({} bytes): {} {}", bytes, to_string(st), detail);
    send_error(st == DecodeStatus::kBadVersion ? wire::Error::BAD_PROTOCOL : wire::Error::BAD_MESSAGE,
               std::string("worker rejected a message: ") + to_string(st), 0);
  }

  // A learner heartbeat: the run's settings if it sends them (older learners do not), and the answer to
  // Hello.
  void on_learner_heartbeat(const wire::Heartbeat& hb) {
    if (hb.has_network() && adopt(worker_network(hb.network()))) return;  // a new socket: wait for its answer
    if (link == Link::Connected) return;
    link = Link::Connected;
    if (work() == Work::Idle) send_ready();
  }

  // A lease starts at once if its weights are here, else after they arrive (on_weights).
  void on_lease(const wire::Lease& lease) {
    if (work() != Work::Idle) {
      ++counters.leases_refused;
      send_error(wire::Error::BAD_LEASE, "worker is busy with lease " + std::to_string(lease_id),
                 lease.lease_id());
      return;
    }
    if (lease.lease_id() == 0 || !lease.has_spec() || lease.spec().episode_id() == 0) {
      ++counters.leases_refused;
      spdlog::warn("garbage lease (id {}): no spec or ids; answered with an Error", lease.lease_id());
      send_error(wire::Error::BAD_LEASE, "lease without spec, lease id or episode id", lease.lease_id());
      send_ready();
      return;
    }
    const auto& pol = lease.spec().policy();
    bool have = true;
    if (pol.has_network()) {
      std::lock_guard lk(cache_mu);
      have = cache.get(pol.network().weights_version()) != nullptr;
    }
    if (have) {
      start(lease);
    } else {
      waiting_for_weights = lease;
      wire::Envelope req;
      req.mutable_weights_request()->set_version(pol.network().weights_version());
      send(std::move(req));
    }
  }

  void on_weights(const wire::Weights& w) {
    std::string why;
    bool ok;
    {
      std::lock_guard lk(cache_mu);
      ok = cache.put(w, &why);
    }
    if (!ok) {
      ++counters.weights_rejected;
      spdlog::warn("rejected weights: {}", why);
      send_error(wire::Error::BAD_WEIGHTS, why, 0);
      return;
    }
    if (opt.on_weights) opt.on_weights(w.version());
    wire::Envelope ack;
    ack.mutable_heartbeat()->set_weights_version(w.version());
    ack.mutable_heartbeat()->set_lease_id(running_lease());
    send(std::move(ack));
    if (waiting_for_weights &&
        waiting_for_weights->spec().policy().network().weights_version() == w.version()) {
      auto lease = std::move(*waiting_for_weights);
      waiting_for_weights.reset();
      start(lease);
    }
  }

  void on_cancel(const wire::Cancel& c) {
    if (running && c.lease_id() == lease_id) {
      spdlog::info("learner cancelled lease {}", lease_id);
      cancel = true;
    }
  }

  // False: the run is over for this worker (unless it persists to serve the next learner).
  bool on_shutdown(const wire::Shutdown& s) {
    spdlog::info("learner says the run is over: {}", s.reason());
    return opt.persist;
  }

  void on_error(const wire::Error& e) {
    if (e.code() == wire::Error::NOT_REGISTERED) {
      spdlog::info("learner does not know us ({}); saying hello again", e.message());
      reconnect();
    } else if (e.code() == wire::Error::BAD_WEIGHTS && waiting_for_weights) {
      spdlog::warn("learner cannot serve the weights our lease needs: {}", e.message());
      send_error(wire::Error::BAD_LEASE, "weights unavailable", waiting_for_weights->lease_id());
      waiting_for_weights.reset();
      send_ready();
    } else {
      spdlog::warn("learner error {}: {}", wire::Error::Code_Name(e.code()), e.message());
    }
  }

  // --- The episode thread ---------------------------------------------------------------------------

  void join_runner() {
    if (runner.joinable()) runner.join();
  }

  void start(const wire::Lease& lease) {
    join_runner();
    lease_id = lease.lease_id();
    cancel = false;
    progress = 0;
    running = true;
    runner = std::thread([this, lease] {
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
      hooks.env_runtime = opt.env_runtime;
      run_episode(lease, hooks);
      ++episodes_done;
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

  // Sends what the episode thread produced; once the episode is over, joins it and asks for the next lease.
  void forward_episode() {
    flush_outbox();
    if (!finished.exchange(false)) return;
    join_runner();
    flush_outbox();
    if (link == Link::Connected && work() == Work::Idle) send_ready();
  }

  // --- The status line ------------------------------------------------------------------------------

  std::string status() {
    counters.episodes = episodes_done.load();
    std::lock_guard lk(cache_mu);
    return worker_status_line(opt.id, counters, running_lease(), progress.load(), cache.newest());
  }

  // While an episode runs, or when a counter moved: an idle daemon waiting for a learner stays quiet.
  void status_if_due(Clock::time_point now) {
    if (now < next_status) return;
    counters.episodes = episodes_done.load();
    if (running || !(counters == shown)) spdlog::info("{}", status());
    shown = counters;
    next_status = now + milliseconds(int64_t(opt.status_every_s * 1000));
  }
};

WorkerDaemon::WorkerDaemon(WorkerOptions opt, NetworkPolicyFactory network)
    : impl_(std::make_unique<Impl>(std::move(opt), std::move(network), stop_)) {
  if (impl_->opt.id.empty()) impl_->opt.id = default_worker_id();
}

WorkerDaemon::~WorkerDaemon() {
  impl_->cancel = true;
  impl_->join_runner();
}

int WorkerDaemon::run() {
  Impl& m = *impl_;
  spdlog::info("worker {} connecting to {}", m.opt.id, m.opt.endpoint);
  m.connect();
  m.next_status = Clock::now();
  while (!stop_.load()) {
    // Settings may change with any heartbeat of the learner, so they are read each turn.
    const auto interval = milliseconds(m.net.heartbeat_interval_ms());
    const auto dead_after = silence_limit(m.net);
    zmq::pollitem_t items[] = {{m.sock->handle(), 0, ZMQ_POLLIN, 0}};
    try {
      zmq::poll(items, 1, milliseconds(5));
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
    }
    if (!m.receive_all()) {
      m.cancel = true;
      m.join_runner();
      spdlog::info("stopping: {}", m.status());
      return 0;
    }
    m.forward_episode();
    const auto now = Clock::now();
    m.status_if_due(now);
    m.heartbeat_if_due(now, interval);
    m.reconnect_if_silent(now, dead_after);
  }
  spdlog::info("stopping: {}", m.status());
  m.cancel = true;
  m.join_runner();
  return 0;
}

}  // namespace fishrl
