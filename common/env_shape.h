// The shape of an environment as the learner needs it: observation size, action size and action box, worked
// out from the config alone, so the learner sizes its policy without building the solver or the fish.
// The environments (worker/pendulum.h, worker/fish/fish_env.h) report the same; test_env_shape holds the two
// in step for the pendulum and every shipped config.
#pragma once
#include <vector>

#include "config.pb.h"

namespace fishrl {

struct EnvShape {
  int obs_dim = 0, act_dim = 0;
  std::vector<float> low, high;  // action box, per action dimension
};

// Pendulum-v1: (cos theta, sin theta, theta dot) -> one torque in [-2, 2].
inline constexpr int kPendulumObs = 3;
inline constexpr float kPendulumMaxTorque = 2.0f;
// The fish: link angles, their rates and y (7), plus 13 pressure sensors when env.fish.pressure_sensors ->
// the changes of the four DOFs per control step, each within +-0.03 (radians; L* for y).
inline constexpr int kFishBodyObs = 7, kFishSensors = 13, kFishActions = 4;
inline constexpr float kFishMaxDelta = 0.03f;

// Throws std::invalid_argument, as make_env does, when the config names no environment.
EnvShape env_shape(const EnvConfig& cfg);

}  // namespace fishrl
