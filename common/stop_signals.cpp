#include "stop_signals.h"

#include <signal.h>

namespace fishrl {
namespace {
void (*g_on_stop)() = nullptr;
void handler(int) {
  if (g_on_stop) g_on_stop();
}
}  // namespace

void install_stop_signals(void (*on_stop)()) {
  g_on_stop = on_stop;
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

}  // namespace fishrl
