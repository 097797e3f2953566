#include "worker_network.h"

#include <google/protobuf/text_format.h>

#include "config_load.h"

namespace fishrl {

NetworkConfig worker_network(const NetworkConfig& net) {
  NetworkConfig w;
  w.set_heartbeat_interval_ms(net.heartbeat_interval_ms());
  w.set_heartbeat_liveness(net.heartbeat_liveness());
  w.set_reconnect_min_ms(net.reconnect_min_ms());
  w.set_reconnect_max_ms(net.reconnect_max_ms());
  w.set_max_message_bytes(net.max_message_bytes());
  return w;
}

std::string check_worker_network(const NetworkConfig& net) {
  std::string body;
  google::protobuf::TextFormat::PrintToString(net, &body);
  try {
    parse_config_text("network {\n" + body + "}\n", "the learner's network settings");
  } catch (const ConfigError& e) {
    std::string why = e.what();
    for (char& c : why)
      if (c == '\n') c = ' ';
    return why;
  }
  return "";
}

std::string describe_worker_network(const NetworkConfig& net) {
  return "heartbeat " + std::to_string(net.heartbeat_interval_ms()) + " ms x " +
         std::to_string(net.heartbeat_liveness()) + ", reconnect back-off " +
         std::to_string(net.reconnect_min_ms()) + "-" + std::to_string(net.reconnect_max_ms()) +
         " ms, messages up to " + std::to_string(net.max_message_bytes()) + " bytes";
}

}  // namespace fishrl
