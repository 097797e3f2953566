#include <stdexcept>

#include "env.h"
#include "fish/fish_env.h"
#include "pendulum.h"

namespace fishrl {

std::unique_ptr<Env> make_env(const EnvConfig& cfg, const EnvRuntime& runtime) {
  switch (cfg.kind_case()) {
    case EnvConfig::kPendulum:
      return std::make_unique<Pendulum>(cfg.pendulum(), cfg.max_steps());
    case EnvConfig::kFish:
      return std::make_unique<fish::FishEnv>(cfg.fish(), cfg.max_steps(), runtime);
    case EnvConfig::KIND_NOT_SET:
      break;
  }
  throw std::invalid_argument("env: no environment chosen; set env { pendulum {} } or env { fish { ... } }");
}

}  // namespace fishrl
