#include "output_dir.h"

#include <filesystem>
#include <stdexcept>

namespace fishrl::tools {

void ensure_output_dir(const std::string& dir, const std::string& option) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (dir.empty()) throw std::invalid_argument(option + ": empty path");
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw std::invalid_argument(option + " " + dir + ": exists and is not a directory");
  fs::create_directories(dir, ec);
  if (ec) throw std::invalid_argument(option + " " + dir + ": cannot be created (" + ec.message() + ")");
}

}  // namespace fishrl::tools
