// What a vorticity picture needs from one instant of the episode, copied out so that all pictures can share
// one colour range and one arrow scale once the run is over: the vorticity field, the pose, and the surface
// pressure at stations along the body.
#pragma once
#include <string>
#include <vector>

#include "fish/fish_env.h"
#include "fish_shape.h"

namespace fishrl::flow {

struct PressureArrow {
  FishShape::Station at;
  double cp = 0;  // 2 (p - p_inf) / (rho U^2), sampled 2 cells outside the surface
};

struct FlowFrame {
  double t = 0;          // episode time of the step's end
  double requested = 0;  // the time asked for (the frame is the first step ending at or after it)
  int nx = 0, ny = 0;
  double h = 0;
  cfd::Vec2 origin;
  std::vector<float> vorticity;  // cell (i, j) at j * nx + i, units U / L*
  fish::State q;
  std::vector<PressureArrow> arrows;
};

// Copies the flow's vorticity and samples the surface pressure like the observation's sensors do: 2 cells out
// along the outward normal (the BDIM band is 1 cell each side), relative to p_inf at x = 0.05 on the centre
// line. Stations whose sample point falls inside the body (the inner side of a bent joint) are dropped.
FlowFrame capture_frame(const fish::FishEnv& env, const FishShape& shape, double t, double requested,
                        int stations_per_side);

}  // namespace fishrl::flow
