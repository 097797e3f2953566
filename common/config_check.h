// Range checks for every number in a config message, driven by the (min)/(max) field options.
#pragma once
#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <string>
#include <vector>

namespace fishrl {

struct FieldProblem {
  std::string path;  // e.g. "network.heartbeat_interval_ms"
  int line = -1;     // 1-based, -1 if the field was not in the text (a default)
  int column = -1;
  std::string message;  // what is wrong, with the allowed range
};

// Walks `msg` (recursively) and reports every numeric field outside its declared range, every non-finite
// float, and every string field that is empty where the schema marks it required by a (min) of 1 on length.
// `tree` (may be null) maps fields to their text locations.
std::vector<FieldProblem> check_ranges(const google::protobuf::Message& msg,
                                       const google::protobuf::TextFormat::ParseInfoTree* tree,
                                       const std::string& prefix = "");

}  // namespace fishrl
