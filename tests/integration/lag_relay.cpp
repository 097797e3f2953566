// lag_relay: a TCP relay that delays every byte by DELAY +- JITTER ms (uniform), keeping order per direction;
// for the multi-host fault test where the kernel lacks tc's netem (the delay half of netem, in user space).
// With HOLD_PEER_IP, SIGUSR1 toggles a hold on what that client sends: its bytes are read and kept, in order,
// and forwarded when the hold ends, so the learner hears nothing from it for a while and then receives it all
// late on the same connection (a link that stalls one way, as a congested or re-routed one does).
//   lag_relay LISTEN_IP:PORT UPSTREAM_IP:PORT DELAY_MS JITTER_MS [SEED [HOLD_PEER_IP]]
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

sockaddr_in parse(const std::string& s) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  const auto colon = s.rfind(':');
  if (colon == std::string::npos || inet_pton(AF_INET, s.substr(0, colon).c_str(), &a.sin_addr) != 1) {
    std::fprintf(stderr, "lag_relay: '%s' is not IP:PORT\n", s.c_str());
    std::exit(2);
  }
  a.sin_port = htons(uint16_t(std::stoi(s.substr(colon + 1))));
  return a;
}

void nonblocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK); }

struct Piece {
  Clock::time_point due;
  std::string bytes;
  std::size_t sent = 0;
};

// One direction of one connection: bytes read from `from` wait in `queue` until due, then go to `to`.
struct Pipe {
  int from = -1, to = -1;
  std::deque<Piece> queue;
  Clock::time_point last_due{};
  bool eof = false;
};

struct Link {
  Pipe up, down;  // client -> upstream, upstream -> client
  bool dead = false;
  bool holdable = false;  // the client is HOLD_PEER_IP
};

volatile sig_atomic_t g_hold = 0;
void toggle_hold(int) { g_hold = !g_hold; }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(
        stderr,
        "usage: lag_relay LISTEN_IP:PORT UPSTREAM_IP:PORT DELAY_MS JITTER_MS [SEED [HOLD_PEER_IP]]\n");
    return 2;
  }
  signal(SIGPIPE, SIG_IGN);
  const sockaddr_in listen_at = parse(argv[1]), upstream = parse(argv[2]);
  const double delay_ms = std::atof(argv[3]), jitter_ms = std::atof(argv[4]);
  std::mt19937_64 rng(argc > 5 ? std::strtoull(argv[5], nullptr, 10) : 1);
  std::uniform_real_distribution<double> jitter(-jitter_ms, jitter_ms);
  in_addr hold_peer{};
  const bool can_hold = argc > 6;
  if (can_hold && inet_pton(AF_INET, argv[6], &hold_peer) != 1) {
    std::fprintf(stderr, "lag_relay: HOLD_PEER_IP '%s' is not an IPv4 address\n", argv[6]);
    return 2;
  }
  signal(SIGUSR1, toggle_hold);
  bool held = false;

  const int lfd = socket(AF_INET, SOCK_STREAM, 0);
  const int one = 1;
  setsockopt(lfd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (bind(lfd, reinterpret_cast<const sockaddr*>(&listen_at), sizeof listen_at) != 0 ||
      listen(lfd, 16) != 0) {
    std::fprintf(stderr, "lag_relay: cannot listen on %s: %s\n", argv[1], std::strerror(errno));
    return 1;
  }
  nonblocking(lfd);
  std::fprintf(stderr, "lag_relay: %s -> %s, %.0f +- %.0f ms\n", argv[1], argv[2], delay_ms, jitter_ms);

  std::vector<std::unique_ptr<Link>> links;
  for (;;) {
    const auto now = Clock::now();
    if (bool(g_hold) != held) {
      held = g_hold;
      std::fprintf(stderr, "lag_relay: %s %s\n", held ? "holding" : "released",
                   can_hold ? argv[6] : "(no peer)");
    }
    // Send what is due; find the next due time for poll's timeout.
    int timeout_ms = 1000;
    for (auto& l : links)
      for (Pipe* p : {&l->up, &l->down}) {
        const bool hold = held && l->holdable && p == &l->up;
        while (!hold && !p->queue.empty() && p->queue.front().due <= now) {
          Piece& q = p->queue.front();
          const ssize_t n = send(p->to, q.bytes.data() + q.sent, q.bytes.size() - q.sent, MSG_NOSIGNAL);
          if (n < 0) {
            if (errno != EAGAIN && errno != EWOULDBLOCK) l->dead = true;
            break;
          }
          q.sent += std::size_t(n);
          if (q.sent < q.bytes.size()) break;
          p->queue.pop_front();
        }
        if (p->eof && p->queue.empty()) l->dead = true;
        if (!hold && !p->queue.empty()) {
          const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(p->queue.front().due - now);
          timeout_ms = std::min<int>(timeout_ms, std::max<int>(1, int(wait.count())));
        }
      }
    std::erase_if(links, [](const std::unique_ptr<Link>& l) {
      if (!l->dead) return false;
      close(l->up.from), close(l->up.to);
      return true;
    });

    std::vector<pollfd> fds{{lfd, POLLIN, 0}};
    for (auto& l : links) fds.push_back({l->up.from, POLLIN, 0}), fds.push_back({l->down.from, POLLIN, 0});
    if (poll(fds.data(), fds.size(), timeout_ms) < 0 && errno != EINTR) return 1;

    if (fds[0].revents & POLLIN) {
      sockaddr_in peer{};
      socklen_t peer_len = sizeof peer;
      const int c = accept(lfd, reinterpret_cast<sockaddr*>(&peer), &peer_len);
      if (c >= 0) {
        const int u = socket(AF_INET, SOCK_STREAM, 0);
        if (connect(u, reinterpret_cast<const sockaddr*>(&upstream), sizeof upstream) != 0) {
          close(c), close(u);
        } else {
          for (int fd : {c, u}) nonblocking(fd), setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
          auto l = std::make_unique<Link>();
          l->up.from = c, l->up.to = u, l->down.from = u, l->down.to = c;
          l->holdable = can_hold && peer.sin_addr.s_addr == hold_peer.s_addr;
          links.push_back(std::move(l));
        }
      }
    }
    char buf[65536];
    for (std::size_t i = 1; i < fds.size(); ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Link& l = *links[(i - 1) / 2];
      Pipe& p = (i - 1) % 2 == 0 ? l.up : l.down;
      const ssize_t n = recv(p.from, buf, sizeof buf, 0);
      if (n > 0) {
        auto due = Clock::now() + std::chrono::microseconds(int64_t((delay_ms + jitter(rng)) * 1000));
        due = std::max(due, p.last_due);  // order kept: a byte never overtakes an earlier one
        p.last_due = due;
        p.queue.push_back({due, std::string(buf, std::size_t(n))});
      } else if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK)) {
        p.eof = true;
      }
    }
  }
}
