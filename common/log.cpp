#include "log.h"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdlib>

namespace fishrl {

void init_logging(const std::string& process_name, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(process_name);
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %n %^%l%$ %v");
  spdlog::set_default_logger(logger);
  const char* env = std::getenv("FISHRL_LOG");
  spdlog::set_level(spdlog::level::from_str(env && *env ? env : level));
}

}  // namespace fishrl
