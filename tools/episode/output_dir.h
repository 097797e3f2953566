// --out-dir handling shared by the tools: create the directory (and parents) or say why not.
#pragma once
#include <string>

namespace fishrl::tools {

// Creates `dir` if needed; throws std::invalid_argument naming `option` if it cannot be created or is a file.
void ensure_output_dir(const std::string& dir, const std::string& option = "--out-dir");

}  // namespace fishrl::tools
