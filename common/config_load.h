// Loading a RunConfig from protobuf text format, with errors that name the file, line and field.
#pragma once
#include <functional>
#include <stdexcept>
#include <string>

#include "config.pb.h"

namespace fishrl {

// Thrown for any bad config: its message is "FILE:LINE:COL: field PATH: what is wrong (allowed range)".
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Parses text (named `source` in messages), rejects unknown fields, checks every number against its range
// (field options in config.proto) and the cross-field rules. Throws ConfigError listing every problem.
// `adjust` (optional) changes the parsed config before the checks, e.g. a tool that forces job.mode, so the
// rules judge what will run while errors still point into the file.
RunConfig parse_config_text(const std::string& text, const std::string& source,
                            const std::function<void(RunConfig&)>& adjust = {});

// Reads and parses a file; a missing or unreadable file is a ConfigError too.
RunConfig load_config_file(const std::string& path, const std::function<void(RunConfig&)>& adjust = {});

// The resolved config (defaults filled in) in text format, as saved into a run directory. Sub-messages marked
// (fishrl.presence) that were not given stay absent, so the saved config loads back meaning the same.
std::string config_to_text(const RunConfig& cfg);

// Any config message with its defaults filled in, in text format: the same text for a config as given and as
// loaded back from a run directory (hashes of configs use it).
std::string text_with_defaults(const google::protobuf::Message& msg);

// A stable hash of the config text without its network section, for checkpoints: a resume with another
// config is warned about, one on another endpoint is not.
std::string config_hash(const RunConfig& cfg);

}  // namespace fishrl
