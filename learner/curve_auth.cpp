#include "curve_auth.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include <cstring>
#include <vector>

namespace fishrl {

namespace {

constexpr const char* kZapEndpoint = "inproc://zeromq.zap.01";  // fixed by RFC 27
constexpr const char* kMonitorEndpoint = "inproc://fishrl.learner.monitor";

std::string z85_of(const zmq::message_t& m) {
  if (m.size() != 32) return "";
  char out[41];
  return zmq_z85_encode(out, static_cast<const uint8_t*>(m.data()), 32) ? std::string(out) : "";
}

std::string peer_address(int fd) {
  sockaddr_storage a{};
  socklen_t n = sizeof a;
  if (getpeername(fd, reinterpret_cast<sockaddr*>(&a), &n) != 0) return "an unknown address";
  char host[INET6_ADDRSTRLEN] = "?";
  int port = 0;
  if (a.ss_family == AF_INET) {
    const auto* s = reinterpret_cast<const sockaddr_in*>(&a);
    inet_ntop(AF_INET, &s->sin_addr, host, sizeof host), port = ntohs(s->sin_port);
  } else if (a.ss_family == AF_INET6) {
    const auto* s = reinterpret_cast<const sockaddr_in6*>(&a);
    inet_ntop(AF_INET6, &s->sin6_addr, host, sizeof host), port = ntohs(s->sin6_port);
  } else {
    return "a local socket";
  }
  return std::string(host) + ":" + std::to_string(port);
}

}  // namespace

ZapHandler::ZapHandler(zmq::context_t& ctx, std::map<std::string, std::string> allowed_z85)
    : sock_(ctx, zmq::socket_type::rep), allowed_(std::move(allowed_z85)) {
  sock_.set(zmq::sockopt::linger, 0);
  sock_.bind(kZapEndpoint);
}

void ZapHandler::handle() {
  for (;;) {
    std::vector<zmq::message_t> req;
    if (!zmq::recv_multipart(sock_, std::back_inserter(req), zmq::recv_flags::dontwait)) return;
    // version, request id, domain, address, routing id, mechanism, credentials...
    auto text = [&](std::size_t i) { return i < req.size() ? req[i].to_string() : std::string(); };
    const std::string mechanism = text(5), address = text(3);
    std::string status = "400", why = "not a CURVE client", user;
    if (req.size() >= 7 && mechanism == "CURVE") {
      const std::string key = z85_of(req[6]);
      if (auto it = allowed_.find(key); it != allowed_.end()) {
        status = "200", why = "OK", user = it->second;
      } else {
        why = "public key not in the allowed list";
        spdlog::warn(
            "connection from {} refused: its CURVE public key {} is not in network.curve.allowed_keys_file",
            address, key);
      }
    }
    (status == "200" ? accepted_ : refused_)++;
    std::vector<zmq::const_buffer> reply = {zmq::str_buffer("1.0"), zmq::buffer(text(1)),
                                            zmq::buffer(status),    zmq::buffer(why),
                                            zmq::buffer(user),      zmq::const_buffer()};
    zmq::send_multipart(sock_, reply, zmq::send_flags::dontwait);
  }
}

HandshakeMonitor::HandshakeMonitor(zmq::context_t& ctx, zmq::socket_t& watched)
    : sock_(ctx, zmq::socket_type::pair) {
  const int events = ZMQ_EVENT_ACCEPTED | ZMQ_EVENT_DISCONNECTED | ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL |
                     ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL | ZMQ_EVENT_HANDSHAKE_SUCCEEDED;
  if (zmq_socket_monitor(watched.handle(), kMonitorEndpoint, events) != 0)
    throw std::runtime_error(std::string("socket monitor: ") + zmq_strerror(zmq_errno()));
  sock_.set(zmq::sockopt::linger, 0);
  sock_.connect(kMonitorEndpoint);
}

void HandshakeMonitor::handle() {
  for (;;) {
    std::vector<zmq::message_t> ev;
    if (!zmq::recv_multipart(sock_, std::back_inserter(ev), zmq::recv_flags::dontwait)) return;
    if (ev.empty() || ev[0].size() < 6) continue;
    uint16_t event;
    int32_t value;
    std::memcpy(&event, ev[0].data(), 2);
    std::memcpy(&value, static_cast<const char*>(ev[0].data()) + 2, 4);
    switch (event) {
      case ZMQ_EVENT_ACCEPTED:
        peer_of_fd_[value] = peer_address(value);
        break;
      case ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL:
      case ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL:
        pending_ =
            "CURVE handshake failed (a worker without --key/--server-key, or with another learner's key)";
        break;
      case ZMQ_EVENT_HANDSHAKE_SUCCEEDED:
        pending_.clear();
        break;
      case ZMQ_EVENT_DISCONNECTED: {
        auto it = peer_of_fd_.find(value);
        const std::string who = it == peer_of_fd_.end() ? "an unknown address" : it->second;
        if (!pending_.empty()) {
          ++refused_;
          uint64_t more = 0;
          // Per host: the port changes with every retry.
          if (log_limit_.allow("handshake", who.substr(0, who.rfind(':')), &more))
            spdlog::warn("connection from {} refused: {}{}", who, pending_,
                         more ? fmt::format(" ({} more from this host)", more) : "");
          pending_.clear();
        }
        if (it != peer_of_fd_.end()) peer_of_fd_.erase(it);
        break;
      }
      default:
        break;
    }
  }
}

}  // namespace fishrl
