#include "wire_weights.h"

#include <google/protobuf/text_format.h>

#include <string>

#include "crc32c.h"

namespace fishrl {

uint64_t wire_version(const ppo::PpoLearner& L) { return L.version() + 1; }

wire::Weights make_weights(const ppo::PpoLearner& L, const PolicyConfig& pc) {
  return make_weights(L.version(), L.weights_blob(), pc);
}

wire::Weights make_weights(uint64_t learner_version, std::string blob, const PolicyConfig& pc) {
  wire::Weights w;
  w.set_version(learner_version + 1);  // as wire_version
  std::string arch;
  google::protobuf::TextFormat::PrintToString(pc, &arch);
  w.set_architecture(arch);
  w.set_blob(std::move(blob));
  w.set_crc32c(crc32c(w.blob()));
  return w;
}

}  // namespace fishrl
