// An action sequence read from a text file, replayed as a policy: one control step a line, act_dim numbers
// separated by commas or spaces ('#' starts a comment); after the last line the last action is held. For
// probing a motion no gait or policy makes (a sideways slide, a chatter) and for replaying a --csv's actions.
#pragma once
#include <memory>
#include <string>

#include "acting_policy.h"

namespace fishrl::tools {

// Throws std::invalid_argument naming the file and line of a bad or short row, or an empty file.
std::unique_ptr<ActingPolicy> read_action_file(const std::string& path, int act_dim);

}  // namespace fishrl::tools
