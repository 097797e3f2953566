// SIGTERM / SIGINT ask a daemon to stop (it finishes cleanly); SIGPIPE is ignored. One setup for every
// process.
#pragma once

namespace fishrl {

// on_stop runs inside the signal handler: it must be async-signal-safe (e.g. store to an atomic flag).
void install_stop_signals(void (*on_stop)());

}  // namespace fishrl
