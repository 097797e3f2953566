// CURVE authentication on the learner's ROUTER socket: who may connect, and a log line with the address of
// every connection refused.
//   ZapHandler: ZeroMQ's authentication protocol (ZAP, RFC 27) on inproc://zeromq.zap.01; a worker whose
//     CURVE handshake reached it (it knows the learner's public key) is let in only if its own public key is
//     in the allowed list.
//   HandshakeMonitor: a socket monitor for the refusals ZAP never sees, a worker without CURVE or with the
//     wrong server key: the handshake fails and the connection closes; the peer's address comes from the
//     accept (getpeername on its fd).
// Both are polled in the learner's event loop (no threads); both must exist before the ROUTER binds.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "rate_limit.h"

namespace fishrl {

class ZapHandler {
 public:
  ZapHandler(zmq::context_t& ctx, std::map<std::string, std::string> allowed_z85);
  zmq::socket_t& socket() { return sock_; }
  // Answers every request waiting on the socket (never blocks).
  void handle();
  uint64_t accepted() const { return accepted_; }
  uint64_t refused() const { return refused_; }

 private:
  zmq::socket_t sock_;
  std::map<std::string, std::string> allowed_;  // Z85 public key -> name
  uint64_t accepted_ = 0, refused_ = 0;
  LogRateLimiter log_limit_{6};  // a refused worker retries every reconnect interval: a few lines a minute
};

class HandshakeMonitor {
 public:
  HandshakeMonitor(zmq::context_t& ctx, zmq::socket_t& watched);
  zmq::socket_t& socket() { return sock_; }
  void handle();
  uint64_t refused() const { return refused_; }

 private:
  zmq::socket_t sock_;
  std::map<int, std::string> peer_of_fd_;
  std::string pending_;  // reason of a handshake failure whose connection has not closed yet
  uint64_t refused_ = 0;
  LogRateLimiter log_limit_{6};
};

}  // namespace fishrl
