#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <thread>
#include <zmq.hpp>

#include "capture_episodes.h"
#include "curve_socket.h"
#include "replay.h"
#include "wire.h"

namespace fishrl::replay {
namespace {

using Clock = std::chrono::steady_clock;

struct Shared {
  std::vector<CapturedEpisode> episodes;
  std::atomic<size_t> next{0};
  std::atomic<uint64_t> frames_sent{0}, episodes_sent{0};
  bool loop = false;
  const CapturedEpisode* take() {
    const size_t i = next.fetch_add(1);
    if (i >= episodes.size() && !loop) return nullptr;
    return &episodes[i % episodes.size()];
  }
};

void replay_worker(zmq::context_t& ctx, const FeedOptions& opt, Shared& sh, int index) {
  const std::string id = "replay-" + std::to_string(getpid()) + "-" + std::to_string(index);
  zmq::socket_t s;
  std::optional<CurveKeyPair> own;
  std::string server;
  if (!opt.key_file.empty())
    own = load_curve_key_pair(opt.key_file), server = load_curve_public_key(opt.server_key_file);
  auto open_socket = [&] {
    s = zmq::socket_t(ctx, zmq::socket_type::dealer);
    if (own) make_curve_client(s, *own, server);
    s.set(zmq::sockopt::routing_id, id);
    s.set(zmq::sockopt::linger, 1000);
    s.set(zmq::sockopt::sndhwm, 100000);
    s.connect(opt.endpoint);
  };
  open_socket();
  EnvelopeWriter w;
  auto last_send = Clock::now();
  auto send = [&](wire::Envelope& env) {
    const std::string p = w.encode(env);
    s.send(zmq::buffer(p), zmq::send_flags::none);  // blocking: back-pressure from the learner
    last_send = Clock::now();
  };
  wire::Envelope hello;
  hello.mutable_hello()->set_worker_id(id);
  hello.mutable_hello()->set_hostname("replay");
  hello.mutable_hello()->set_pid(uint32_t(getpid()));
  wire::Envelope ready;
  ready.mutable_ready();
  auto last_recv = Clock::now();
  bool busy = false;
  uint64_t lease_id = 0;
  auto register_ = [&] {
    hello.mutable_hello()->set_lease_id(busy ? lease_id : 0);
    send(hello);
    if (!busy) send(ready);
  };
  register_();
  bool exhausted = false;
  while (true) {
    zmq::message_t msg;
    if (!s.recv(msg, zmq::recv_flags::dontwait)) {
      if (exhausted) return;
      const auto silent = Clock::now() - last_recv;
      if (silent > std::chrono::seconds(30)) {
        spdlog::warn("{}: learner silent for 30 s; giving up", id);
        return;
      }
      // A Hello sent before the learner bound can be lost: like a worker, start over on a fresh socket
      // (closing the old one discards what it still queues, so nothing arrives twice).
      if (silent > std::chrono::seconds(1)) {
        s.set(zmq::sockopt::linger, 0);
        s.close();
        open_socket();
        register_();
        last_recv = Clock::now() - std::chrono::milliseconds(500);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      if (Clock::now() - last_send > std::chrono::milliseconds(100)) {
        wire::Envelope hb;
        hb.mutable_heartbeat();
        send(hb);
      }
      continue;
    }
    wire::Envelope env;
    std::string detail;
    last_recv = Clock::now();
    if (decode_envelope(msg.data(), msg.size(), &env, &detail) != DecodeStatus::kOk) continue;
    if (env.has_shutdown()) return;
    if (env.has_error() && env.error().code() == wire::Error::NOT_REGISTERED) register_();
    if (!env.has_lease()) continue;
    const auto& lease = env.lease();
    const CapturedEpisode* ep = sh.take();
    if (!ep) {
      // Nothing left to replay: hand the lease back so the learner reissues it elsewhere, then leave.
      wire::Envelope e;
      e.mutable_error()->set_code(wire::Error::BAD_LEASE);
      e.mutable_error()->set_message("replay capture exhausted");
      e.mutable_error()->set_lease_id(lease.lease_id());
      send(e);
      exhausted = true;
      continue;
    }
    const auto t0 = Clock::now();
    busy = true;
    lease_id = lease.lease_id();
    uint64_t sent = 0;
    for (const auto& c : ep->chunks) {
      wire::Envelope ce;
      auto* chunk = ce.mutable_chunk();
      *chunk = c;
      chunk->set_lease_id(lease.lease_id());
      chunk->set_episode_id(lease.spec().episode_id());
      chunk->set_attempt(lease.spec().attempt());
      send(ce);
      sent += c.frames_size();
      if (opt.rate_hz > 0)
        std::this_thread::sleep_until(t0 + std::chrono::duration<double>(sent / opt.rate_hz));
    }
    wire::Envelope se;
    auto* sum = se.mutable_summary();
    *sum = ep->summary;
    sum->set_lease_id(lease.lease_id());
    sum->set_episode_id(lease.spec().episode_id());
    sum->set_attempt(lease.spec().attempt());
    send(se);
    busy = false;
    send(ready);
    sh.frames_sent += sent;
    ++sh.episodes_sent;
  }
}

}  // namespace

int feed(const std::string& path, const FeedOptions& opt) {
  if (!opt.key_file.empty()) {  // here, so a bad key file is an error message and not a thread's abort
    load_curve_key_pair(opt.key_file);
    load_curve_public_key(opt.server_key_file);
  }
  Shared sh;
  sh.loop = opt.loop;
  CaptureStats st =
      read_captured_episodes(path, [&](CapturedEpisode&& e) { sh.episodes.push_back(std::move(e)); });
  if (sh.episodes.empty()) throw std::runtime_error(path + " holds no complete episode to replay");
  spdlog::info("replaying {} episodes ({} frames) from {} into {} as {} workers", sh.episodes.size(),
               st.frames, path, opt.endpoint, opt.workers);
  zmq::context_t ctx(1);
  const auto t0 = Clock::now();
  std::vector<std::thread> th;
  for (uint32_t i = 0; i < opt.workers; ++i) th.emplace_back([&, i] { replay_worker(ctx, opt, sh, int(i)); });
  for (auto& t : th) t.join();
  const double el = std::chrono::duration<double>(Clock::now() - t0).count();
  spdlog::info("replayed {} episodes, {} frames in {:.2f} s ({:.0f} frames/s)", sh.episodes_sent.load(),
               sh.frames_sent.load(), el, sh.frames_sent.load() / std::max(el, 1e-9));
  return 0;
}

}  // namespace fishrl::replay
