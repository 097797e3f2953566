#include "env_compare.h"

#include <google/protobuf/util/message_differencer.h>

#include "config_load.h"

namespace fishrl {

std::string env_difference(const EnvConfig& before, const EnvConfig& now) {
  RunConfig a, b;
  *a.mutable_env() = now;
  *b.mutable_env() = before;
  a = parse_config_text(config_to_text(a), "now");
  b = parse_config_text(config_to_text(b), "before");
  std::string diff;
  google::protobuf::util::MessageDifferencer d;
  d.ReportDifferencesToString(&diff);
  return d.Compare(b.env(), a.env()) ? "" : diff;
}

}  // namespace fishrl
