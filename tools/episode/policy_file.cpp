#include "policy_file.h"

#include <google/protobuf/text_format.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "checkpoint.h"
#include "crc32c.h"
#include "env_shape.h"
#include "policy_runtime.h"

namespace fishrl::tools {

wire::Weights load_policy_weights(const std::string& path, const RunConfig& cfg) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw std::runtime_error(path + ": no such file or directory");
  std::string magic(4, '\0');
  if (!fs::is_directory(path, ec)) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot be read");
    in.read(magic.data(), 4);
    if (in.gcount() != 4) throw std::runtime_error(path + ": too short to be a checkpoint or weights file");
  }
  wire::Weights w;
  std::string arch;
  google::protobuf::TextFormat::PrintToString(cfg.policy(), &arch);
  w.set_architecture(arch);
  try {
    if (magic == "FRW1") {
      // A bare blob: PolicyRuntime::from_blob checks its checksum and architecture when the policy is built.
      w.set_blob(ppo::read_file(path));
      w.set_version(1);
    } else {
      // A checkpoint or a run directory: its policy alone, the weights --eval sends from it.
      policy::set_torch_threads(1, 1);
      const ppo::CheckpointPolicy p = ppo::load_checkpoint_policy(path, cfg.policy(), env_shape(cfg.env()));
      w.set_blob(p.blob);
      w.set_version(p.version + 1);  // wire versions start at 1, as the learner sends them
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what() +
                             " (the policy must come from a run with this --config's policy and env)");
  }
  w.set_crc32c(crc32c(w.blob()));
  return w;
}

}  // namespace fishrl::tools
