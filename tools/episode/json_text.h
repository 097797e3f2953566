// JSON string quoting for the tools' one-line reports (paths and early-stop reasons are the only strings).
#pragma once
#include <cstdio>
#include <string>

namespace fishrl::tools {

// json_quote("a\"b") = "\"a\\\"b\"": quotes, backslashes and control characters escaped.
inline std::string json_quote(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += char(c);
    } else if (c < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += char(c);
    }
  }
  return o + "\"";
}

}  // namespace fishrl::tools
