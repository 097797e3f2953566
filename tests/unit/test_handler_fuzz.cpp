// Bounded fuzz of the learner's message handler: garbage of every kind from hostile peers, interleaved
// with one honest worker. The handler must keep serving and the honest worker's data must all arrive.
// Also the handler's part in abandoning an episode that fails every attempt.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "config_load.h"
#include "job.h"
#include "message_handler.h"

using namespace fishrl;

namespace {

struct Harness {
  RunConfig cfg;
  WorkerRegistry registry{64};
  LeaseTable table{RunConfig().learner().max_episode_attempts()};  // the shipped cap
  std::unique_ptr<Job> job;
  std::unique_ptr<MessageHandler> handler;
  uint64_t chunks = 0, episodes = 0;
  std::vector<Outgoing> out;
  explicit Harness(uint32_t episodes_wanted, const std::string& network = "") {
    cfg = parse_config_text("network { max_workers: 64 " + network + " } job { episodes: " +
                                std::to_string(episodes_wanted) + " } env { pendulum {} }",
                            "fuzz");
    job = make_rollout_job(cfg);
    AcceptSink sink;
    sink.chunk = [this](const wire::FrameChunk&) { ++chunks; };
    sink.episode = [this](CompletedEpisode&&) { ++episodes; };
    handler = std::make_unique<MessageHandler>(cfg, registry, table, *job, sink);
  }
  void deliver(const std::string& peer, const std::string& bytes, double t) {
    handler->handle(peer, bytes.data(), bytes.size(), t, out);
  }
};

std::string enc(wire::Envelope e) {
  e.set_protocol_version(kProtocolVersion);
  return e.SerializeAsString();
}

wire::Envelope hello(const std::string& id) {
  wire::Envelope e;
  e.mutable_hello()->set_worker_id(id);
  return e;
}

}  // namespace

TEST(HandlerFuzz, HostilePeersDoNotDisturbAnHonestWorker) {
  Harness h(30);
  std::mt19937_64 rng(12345);
  double t = 0;
  h.deliver("honest", enc(hello("honest")), t);
  wire::Envelope ready;
  ready.mutable_ready();
  h.deliver("honest", enc(ready), t);
  h.handler->tick(t, h.out);
  uint64_t honest_frames = 0;
  std::vector<std::string> garbage_kinds;
  int rounds = 0;
  while (h.episodes < 30 && rounds < 100000) {
    ++rounds;
    t += 0.001;
    // The honest worker: find its lease in the outbox and answer it with two chunks and a summary.
    std::optional<wire::Lease> lease;
    for (auto& o : h.out)
      if (o.to == "honest" && o.env.has_lease()) lease = o.env.lease();
    h.out.clear();
    if (lease) {
      for (uint32_t c = 0; c < 2; ++c) {
        wire::Envelope e;
        auto* ch = e.mutable_chunk();
        ch->set_lease_id(lease->lease_id());
        ch->set_episode_id(lease->spec().episode_id());
        ch->set_attempt(lease->spec().attempt());
        ch->set_chunk_index(c);
        for (int i = 0; i < 10; ++i) {
          auto* f = ch->add_frames();
          f->set_step(c * 10 + i);
          for (int k = 0; k < 20; ++k) f->add_obs(float(k));
          f->set_reward(-1);
        }
        h.deliver("honest", enc(e), t);
        honest_frames += 10;
      }
      wire::Envelope s;
      auto* sm = s.mutable_summary();
      sm->set_lease_id(lease->lease_id());
      sm->set_episode_id(lease->spec().episode_id());
      sm->set_attempt(lease->spec().attempt());
      sm->set_chunks(2);
      sm->set_steps(20);
      h.deliver("honest", enc(s), t);
      h.deliver("honest", enc(ready), t);
    }
    // Hostile traffic: several messages per honest one.
    for (int k = 0; k < 60; ++k) {
      const std::string peer = "evil" + std::to_string(rng() % 200);  // more peers than max_workers
      const int kind = int(rng() % 9);
      std::string bytes;
      if (kind == 0) {  // random bytes
        bytes.resize(rng() % 300);
        for (auto& c : bytes) c = char(rng());
      } else if (kind == 1) {  // truncated valid chunk
        wire::Envelope e;
        e.mutable_chunk()->set_episode_id(1 + rng() % 40);
        e.mutable_chunk()->add_frames()->add_obs(1.f);
        bytes = enc(e);
        bytes.resize(rng() % bytes.size());
      } else if (kind == 2) {  // wrong protocol version
        wire::Envelope e = hello(peer);
        e.set_protocol_version(uint32_t(rng() % 5 + 2));
        bytes = e.SerializeAsString();
      } else if (kind == 3) {  // NaN frames from a registered peer
        h.deliver(peer, enc(hello(peer)), t);
        wire::Envelope e;
        auto* ch = e.mutable_chunk();
        ch->set_episode_id(1);
        ch->set_lease_id(1);
        ch->add_frames()->add_obs(NAN);
        bytes = enc(e);
      } else if (kind == 4) {  // frames for unknown or finished episodes, forged lease ids
        h.deliver(peer, enc(hello(peer)), t);
        wire::Envelope e;
        auto* ch = e.mutable_chunk();
        ch->set_episode_id(rng() % 40);
        ch->set_lease_id(rng() % 40);
        ch->set_attempt(uint32_t(rng() % 3));
        ch->set_chunk_index(uint32_t(rng() % 3));
        ch->add_frames()->set_step(uint32_t(rng() % 3));
        bytes = enc(e);
      } else if (kind == 5) {  // Hello flood
        bytes = enc(hello(peer));
      } else if (kind == 6) {  // forged summaries
        wire::Envelope e;
        e.mutable_summary()->set_episode_id(rng() % 40);
        e.mutable_summary()->set_lease_id(rng() % 40);
        e.mutable_summary()->set_chunks(uint32_t(rng() % 3));
        bytes = enc(e);
      } else if (kind == 7) {  // bit flips of a valid message
        wire::Envelope e;
        e.mutable_heartbeat()->set_lease_id(rng());
        bytes = enc(e);
        for (int f = 0; f < 3; ++f) bytes[rng() % bytes.size()] ^= char(1 << (rng() % 8));
      } else {  // learner-to-worker messages sent to the learner
        wire::Envelope e;
        e.mutable_lease()->set_lease_id(rng());
        bytes = enc(e);
      }
      h.deliver(peer, bytes, t);
    }
    h.handler->tick(t, h.out);
  }
  EXPECT_EQ(h.episodes, 30u);
  EXPECT_LE(h.registry.size(), 64u);
  EXPECT_GT(h.handler->stats().messages, 1500u);
  EXPECT_GT(h.handler->stats().bad_messages, 500u);
  // Every accepted chunk is the honest worker's: 2 per episode.
  EXPECT_EQ(h.chunks, 2 * h.episodes);
  EXPECT_EQ(h.handler->stats().frames_accepted, 20 * h.episodes);
}

// "a" takes the one episode's lease, "b" registers, then "a" goes silent while "b" keeps heartbeating until
// t = 7 s (past liveness x interval, 5 s by default). Returns the lease "a" held.
uint64_t lease_then_fall_silent(Harness& h) {
  wire::Envelope ready;
  ready.mutable_ready();
  h.deliver("a", enc(hello("a")), 0);
  h.deliver("a", enc(ready), 0);
  h.handler->tick(0, h.out);
  const auto lease = h.table.lease_of("a");
  EXPECT_TRUE(lease);
  h.deliver("b", enc(hello("b")), 0.5);
  h.deliver("b", enc(ready), 0.5);
  wire::Envelope hb;
  hb.mutable_heartbeat();
  for (double t = 1; t < 7; t += 0.5) {
    h.deliver("b", enc(hb), t);
    h.handler->tick(t, h.out);
  }
  return lease.value_or(0);
}

TEST(HandlerFuzz, SilentWorkerLosesItsLeaseToAnother) {
  Harness h(1);
  ASSERT_NE(lease_then_fall_silent(h), 0u);
  EXPECT_FALSE(h.table.lease_of("a"));
  EXPECT_TRUE(h.table.lease_of("b"));
  EXPECT_EQ(h.handler->stats().workers_lost, 1u);
}

// The stalled link of integration.netns_partition: "a" is purged while its sends are held up, and its chunk
// of the old attempt arrives afterwards. It is dropped (and counted), never accepted, and "a" is told to say
// Hello.
TEST(HandlerFuzz, ALateChunkFromAPurgedWorkerIsDroppedAndCounted) {
  Harness h(1);
  const uint64_t lease = lease_then_fall_silent(h);
  ASSERT_NE(lease, 0u);
  ASSERT_EQ(h.handler->stats().workers_lost, 1u);
  h.out.clear();
  wire::Envelope chunk;
  auto* c = chunk.mutable_chunk();
  c->set_lease_id(lease);
  c->set_episode_id(1);
  c->set_attempt(1);
  c->set_chunk_index(0);
  c->add_frames();
  h.deliver("a", enc(chunk), 7.2);
  EXPECT_EQ(h.chunks, 0u);
  EXPECT_EQ(h.handler->stats().chunks_dropped, 1u);
  EXPECT_EQ(h.handler->stats().frames_accepted, 0u);
  ASSERT_EQ(h.out.size(), 1u);
  EXPECT_EQ(h.out[0].to, "a");
  EXPECT_EQ(h.out[0].env.error().code(), wire::Error::NOT_REGISTERED);
}

// A worker whose env throws on every attempt of the one episode: after learner.max_episode_attempts the
// episode is abandoned, the job hears of it, and the rollout ends (failed) instead of reissuing it forever.
// A busy worker that refuses the lease (as after a learner restart) costs the episode nothing.
TEST(HandlerFuzz, AnEpisodeThatAlwaysFailsIsAbandonedAndTheJobEnds) {
  Harness h(1);
  wire::Envelope ready;
  ready.mutable_ready();
  h.deliver("w", enc(hello("w")), 0);
  h.deliver("w", enc(ready), 0);
  h.handler->tick(0, h.out);
  for (auto& o : h.out)
    if (o.env.has_lease()) {
      wire::Envelope busy;
      busy.mutable_error()->set_code(wire::Error::BAD_LEASE);
      busy.mutable_error()->set_message("worker is busy with lease 7");
      busy.mutable_error()->set_lease_id(o.env.lease().lease_id());
      h.deliver("w", enc(busy), 0);
    }
  h.out.clear();
  ASSERT_EQ(h.table.reissued(), 1u);
  h.deliver("w", enc(ready), 0);
  double t = 0;
  int leases = 0;
  for (int round = 0; round < 10 && !h.job->done(); ++round, t += 0.1) {
    h.handler->tick(t, h.out);
    std::optional<wire::Lease> lease;
    for (auto& o : h.out)
      if (o.to == "w" && o.env.has_lease()) lease = o.env.lease();
    h.out.clear();
    if (!lease) continue;
    ++leases;
    wire::Envelope hb;  // as the worker starts the lease
    hb.mutable_heartbeat()->set_lease_id(lease->lease_id());
    h.deliver("w", enc(hb), t);
    wire::Envelope e;
    e.mutable_error()->set_code(wire::Error::ENV_FAILURE);
    e.mutable_error()->set_message("reset threw");
    e.mutable_error()->set_lease_id(lease->lease_id());
    h.deliver("w", enc(e), t);
    h.deliver("w", enc(ready), t);
  }
  EXPECT_EQ(leases, 3);
  EXPECT_TRUE(h.job->done());
  EXPECT_EQ(h.job->failure(), "1 of 1 episodes abandoned (last: worker error: ENV_FAILURE reset threw)");
  EXPECT_EQ(h.handler->stats().episodes_abandoned, 1u);
  EXPECT_EQ(h.handler->stats().workers_lost, 0u);  // the worker is alive; only its episodes failed
  EXPECT_EQ(h.table.abandoned(), 1u);
  EXPECT_EQ(h.episodes, 0u);
}

// Workers take heartbeat, liveness, back-off and message size from the learner: the answer to a Hello and
// every heartbeat after it carry the config's values, so no worker runs on a second set of defaults.
TEST(HandlerFuzz, EveryHeartbeatCarriesTheRunsNetworkSettings) {
  Harness h(1,
            "heartbeat_interval_ms: 200 heartbeat_liveness: 3 reconnect_min_ms: 100 reconnect_max_ms: 900 "
            "max_message_bytes: 1000000 bind: \"tcp://0.0.0.0:7777\"");
  h.deliver("w", enc(hello("w")), 0);
  ASSERT_EQ(h.out.size(), 1u);
  ASSERT_TRUE(h.out[0].env.has_heartbeat()) << "a Hello is answered with a heartbeat";
  h.handler->tick(0.25, h.out);  // silent towards "w" for more than an interval: a heartbeat goes out
  ASSERT_EQ(h.out.size(), 2u);
  for (const auto& o : h.out) {
    ASSERT_TRUE(o.env.has_heartbeat());
    const NetworkConfig& n = o.env.heartbeat().network();
    EXPECT_EQ(n.heartbeat_interval_ms(), 200u);
    EXPECT_EQ(n.heartbeat_liveness(), 3u);
    EXPECT_EQ(n.reconnect_min_ms(), 100u);
    EXPECT_EQ(n.reconnect_max_ms(), 900u);
    EXPECT_EQ(n.max_message_bytes(), 1000000u);
    EXPECT_FALSE(n.has_bind()) << "only what a worker needs crosses the wire";
  }
}
