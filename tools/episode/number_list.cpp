#include "number_list.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace fishrl::tools {

std::vector<double> parse_number_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    // Blanks around an item are harmless ("0, 1"); anything else left over is a typo worth reporting.
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    item = b == std::string::npos ? "" : item.substr(b, e - b + 1);
    if (item.empty())
      throw std::invalid_argument(option + ": empty item in '" + text + "' (give comma-separated numbers)");
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(item.c_str(), &end);
    if (end != item.c_str() + item.size() || errno == ERANGE || !std::isfinite(v))
      throw std::invalid_argument(option + ": '" + item + "' is not a finite number");
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace fishrl::tools
