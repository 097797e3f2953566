// Which control steps a list of requested episode times falls on: time Ti is served by the first control step
// whose end time (step + 1) * control_dt is >= Ti, so a snapshot never shows the flow before the time asked
// for.
#pragma once
#include <cstddef>
#include <vector>

namespace fishrl::tools {

class StepSchedule {
 public:
  StepSchedule() = default;
  // times: episode times (any order, repeats allowed); control_dt: the step length, for the round-off margin.
  StepSchedule(std::vector<double> times, double control_dt);
  // Indices (into the times given) of the requests that become due at a step ending at t_end; each request is
  // returned once, at the first step that reaches it.
  std::vector<std::size_t> due(double t_end);
  // Indices never served so far (e.g. the episode stopped early).
  std::vector<std::size_t> pending() const;
  const std::vector<double>& times() const { return times_; }

 private:
  std::vector<double> times_;
  std::vector<bool> served_;
  double slack_ = 0;
};

}  // namespace fishrl::tools
