// Logging setup shared by every process: one spdlog logger, level from --log-level or FISHRL_LOG.
#pragma once
#include <spdlog/spdlog.h>

#include <string>

namespace fishrl {

// Sets the default logger's name (shown on every line) and level ("trace".."off"); FISHRL_LOG overrides.
void init_logging(const std::string& process_name, const std::string& level = "info");

}  // namespace fishrl
