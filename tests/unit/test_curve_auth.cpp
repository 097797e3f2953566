// CURVE on loopback: the learner side (ROUTER as CURVE server, ZapHandler, HandshakeMonitor) lets in the
// allowed worker and refuses, with a count each, a worker whose key is not allowed (ZAP), a worker without
// CURVE and a worker with another learner's key (handshake); none of the refused gets a message through.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "curve_auth.h"
#include "curve_socket.h"

using namespace fishrl;
using namespace std::chrono_literals;

namespace {

struct Learner {
  zmq::context_t ctx{1};
  CurveKeyPair key = generate_curve_key_pair();
  std::unique_ptr<ZapHandler> zap;
  zmq::socket_t router{ctx, zmq::socket_type::router};
  std::unique_ptr<HandshakeMonitor> monitor;
  std::string endpoint;
  std::vector<std::string> received;  // payloads, by any peer

  explicit Learner(std::map<std::string, std::string> allowed) {
    zap = std::make_unique<ZapHandler>(ctx, std::move(allowed));
    monitor = std::make_unique<HandshakeMonitor>(ctx, router);
    make_curve_server(router, key);
    router.set(zmq::sockopt::linger, 0);
    router.bind("tcp://127.0.0.1:*");
    endpoint = router.get(zmq::sockopt::last_endpoint);
  }
  // Serves for `d`: ZAP requests, monitor events, and messages (id + payload) into `received`.
  void serve(std::chrono::milliseconds d) {
    const auto end = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < end) {
      zmq::pollitem_t items[] = {{router.handle(), 0, ZMQ_POLLIN, 0},
                                 {zap->socket().handle(), 0, ZMQ_POLLIN, 0},
                                 {monitor->socket().handle(), 0, ZMQ_POLLIN, 0}};
      zmq::poll(items, 3, 20ms);
      zap->handle();
      monitor->handle();
      std::vector<zmq::message_t> parts;
      while (zmq::recv_multipart(router, std::back_inserter(parts), zmq::recv_flags::dontwait)) {
        if (parts.size() == 2) received.push_back(parts[1].to_string());
        parts.clear();
      }
    }
  }
};

zmq::socket_t dealer(zmq::context_t& ctx, const std::string& ep, const CurveKeyPair* own,
                     const std::string* server) {
  zmq::socket_t d(ctx, zmq::socket_type::dealer);
  d.set(zmq::sockopt::linger, 0);
  if (own) make_curve_client(d, *own, *server);
  d.connect(ep);
  return d;
}

TEST(CurveAuth, OnlyTheAllowedWorkerGetsThrough) {
  const CurveKeyPair good = generate_curve_key_pair(), stranger = generate_curve_key_pair();
  const CurveKeyPair other_learner = generate_curve_key_pair();
  Learner L({{good.public_z85, "good"}});
  zmq::context_t wctx{1};
  auto g = dealer(wctx, L.endpoint, &good, &L.key.public_z85);
  auto s = dealer(wctx, L.endpoint, &stranger, &L.key.public_z85);
  auto n = dealer(wctx, L.endpoint, nullptr, nullptr);
  auto w = dealer(wctx, L.endpoint, &good, &other_learner.public_z85);
  for (auto* d : {&g, &s, &n, &w}) d->send(zmq::str_buffer("hello"), zmq::send_flags::dontwait);
  L.serve(1500ms);
  EXPECT_EQ(L.received, std::vector<std::string>{"hello"});  // the allowed worker's only
  EXPECT_EQ(L.zap->accepted(), 1u);
  EXPECT_GE(L.zap->refused(), 1u);      // the stranger (it retries: one refusal per attempt)
  EXPECT_GE(L.monitor->refused(), 2u);  // no CURVE, and the wrong server key
}

TEST(CurveAuth, WithoutAZapHandlerEveryClientWithTheServerKeyGetsIn) {
  // libzmq 4.3 lets CURVE clients in when nobody answers ZAP (ZAP_ENFORCE_DOMAIN is draft API): this is why
  // the learner binds its ZapHandler before its ROUTER. If a libzmq changes this, the ordering stays right.
  zmq::context_t ctx{1};
  const CurveKeyPair key = generate_curve_key_pair(), worker = generate_curve_key_pair();
  zmq::socket_t router(ctx, zmq::socket_type::router);
  make_curve_server(router, key);
  router.set(zmq::sockopt::linger, 0);
  router.bind("tcp://127.0.0.1:*");
  zmq::context_t wctx{1};
  auto d = dealer(wctx, router.get(zmq::sockopt::last_endpoint), &worker, &key.public_z85);
  d.send(zmq::str_buffer("hello"), zmq::send_flags::dontwait);
  std::vector<zmq::message_t> parts;
  const auto end = std::chrono::steady_clock::now() + 800ms;
  bool got = false;
  while (!got && std::chrono::steady_clock::now() < end) {
    zmq::pollitem_t items[] = {{router.handle(), 0, ZMQ_POLLIN, 0}};
    zmq::poll(items, 1, 50ms);
    got = bool(zmq::recv_multipart(router, std::back_inserter(parts), zmq::recv_flags::dontwait));
  }
  EXPECT_TRUE(got);
}

}  // namespace
