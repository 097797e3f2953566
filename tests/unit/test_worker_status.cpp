// The worker's status line: counters that are not logged one by one show here, only when not zero.
#include <gtest/gtest.h>

#include "worker_status.h"

using namespace fishrl;

TEST(WorkerStatus, QuietWhileNothingGoesWrong) {
  WorkerCounters c;
  c.episodes = 3;
  EXPECT_EQ(worker_status_line("w1", c, 17, 40, 2), "worker w1 | episodes 3 | lease 17 step 40 | weights v2");
  EXPECT_EQ(worker_status_line("w1", c, 0, 0, 0), "worker w1 | episodes 3 | idle | weights v0");
}

TEST(WorkerStatus, ShowsEveryFaultCounterThatMoved) {
  WorkerCounters c;
  c.send_drops = 4;
  c.too_large = 1;
  c.reconnects = 2;
  c.bad_messages = 5;
  c.weights_rejected = 6;
  c.leases_refused = 7;
  c.settings_rejected = 8;
  EXPECT_EQ(
      worker_status_line("w", c, 0, 0, 1),
      "worker w | episodes 0 | idle | weights v1 | send drops 4 too large 1 reconnects 2 bad msgs 5 weights "
      "rejected 6 leases refused 7 settings rejected 8");
}
