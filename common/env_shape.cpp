#include "env_shape.h"

#include <stdexcept>

namespace fishrl {

EnvShape env_shape(const EnvConfig& cfg) {
  EnvShape s;
  switch (cfg.kind_case()) {
    case EnvConfig::kPendulum:
      s.obs_dim = kPendulumObs, s.act_dim = 1;
      s.low = {-kPendulumMaxTorque}, s.high = {kPendulumMaxTorque};
      return s;
    case EnvConfig::kFish:
      s.obs_dim = cfg.fish().pressure_sensors() ? kFishBodyObs + kFishSensors : kFishBodyObs;
      s.act_dim = kFishActions;
      s.low.assign(kFishActions, -kFishMaxDelta), s.high.assign(kFishActions, kFishMaxDelta);
      return s;
    case EnvConfig::KIND_NOT_SET:
      break;
  }
  throw std::invalid_argument("env: no environment chosen; set env { pendulum {} } or env { fish { ... } }");
}

}  // namespace fishrl
