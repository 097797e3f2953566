// Strict parsing of the comma-separated number lists the tools take (--gait, --snapshots, --times): every
// item must be a whole finite number, so "1.5x", "", "nan" or "1e999" are refused with the option named.
#pragma once
#include <string>
#include <vector>

namespace fishrl::tools {

// parse_number_list("0.5,1,2", "--times") = {0.5, 1, 2}. Throws std::invalid_argument naming `option` and the
// offending item.
std::vector<double> parse_number_list(const std::string& text, const std::string& option);

}  // namespace fishrl::tools
