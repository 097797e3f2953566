#include "step_schedule.h"

namespace fishrl::tools {

StepSchedule::StepSchedule(std::vector<double> times, double control_dt)
    : times_(std::move(times)), served_(times_.size(), false), slack_(1e-6 * control_dt) {}

std::vector<std::size_t> StepSchedule::due(double t_end) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < times_.size(); ++i)
    // (n + 1) * dt is not exact in binary: 150 * 0.01 may land a hair below 1.5, so allow round-off.
    if (!served_[i] && t_end >= times_[i] - slack_) served_[i] = true, out.push_back(i);
  return out;
}

std::vector<std::size_t> StepSchedule::pending() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < times_.size(); ++i)
    if (!served_[i]) out.push_back(i);
  return out;
}

}  // namespace fishrl::tools
