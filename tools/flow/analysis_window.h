// Which part of the episode the flow analysis averages over: the last whole period of the motion. The period
// is 2 pi / omega for a trig gait (one omega for every degree of freedom); a trained policy has no omega, so
// its period is the dominant one of theta_3 (the tail, the largest and most regular motion), from a DFT of
// the angle series.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "config.pb.h"

namespace fishrl::flow {

struct MotionPeriod {
  double period = 0;   // time units (L*/U)
  std::string source;  // "gait omega" or "dft theta_3"
};

// The gait's period if it has one (omega > 0), else the dominant period of theta3 (sampled every dt); nullopt
// when neither exists (a constant motion).
std::optional<MotionPeriod> motion_period(const std::optional<TrigGait>& gait,
                                          const std::vector<double>& theta3, double dt);

struct AnalysisWindow {
  double period = 0;  // the motion's period (or the whole episode when it has none)
  std::string period_source;
  uint32_t first_step = 0;  // steps first_step .. last_step (inclusive) are averaged over
  uint32_t last_step = 0;
  double t0 = 0, t1 = 0;     // episode times: start of first_step, end of last_step
  bool whole_period = true;  // false if the episode is shorter than one period (the window is then all of it)
};

// The last round(period / dt) steps of an episode of `steps` steps.
AnalysisWindow last_whole_period(std::optional<MotionPeriod> p, uint32_t steps, double dt);

// n evenly spaced phases k T / n (k = 0 .. n-1) of the motion inside the window, phase 0 at t = 0 of the
// episode (for a gait: omega t = 0 mod 2 pi), in time order; each time is served by the first step ending at
// or after it.
std::vector<double> phase_times(const AnalysisWindow& w, int n);

}  // namespace fishrl::flow
