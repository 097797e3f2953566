// The motion's dominant period and the evaluation window of whole periods over which the fish's
// coefficients are averaged once the flow is periodic.
#pragma once
#include <array>
#include <cstddef>
#include <vector>

namespace fishrl::fish {

// dominant_frequency(series, dt) = the frequency (cycles per time unit) of the least-squares sinusoid that
// explains most of the channels' summed variance, after removing each channel's least-squares line (a
// drifting y is not a period). Scanned on
// a grid 4x finer than the record's resolution 1/(N dt) from one cycle per record to Nyquist, then refined
// by golden section around the best bin. 0 when the motion is (numerically) still or has < 8 samples.
double dominant_frequency(const std::vector<std::array<double, 4>>& series, double dt);

// The window: the last `periods` whole periods of an n_steps record (steps of length dt), dropping at
// least `transient_periods` from its start; periods == 0 (and first_step 0) when the record is shorter.
struct Window {
  std::size_t first_step = 0;  // index of the first step inside the window
  int periods = 0;
};
Window whole_period_window(std::size_t n_steps, double dt, double frequency, int transient_periods);

}  // namespace fishrl::fish
