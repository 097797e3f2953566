// The network settings a learner hands its workers: exactly the fields a worker shares, judged by the rules a
// config file gets, with the schema's defaults as the one fallback.
#include <gtest/gtest.h>

#include "config_load.h"
#include "worker_network.h"

using namespace fishrl;

TEST(WorkerNetwork, CarriesTheWorkersFieldsAndNothingElse) {
  const RunConfig cfg = parse_config_text(
      "network { bind: \"tcp://0.0.0.0:7000\" heartbeat_interval_ms: 200 heartbeat_liveness: 3 "
      "reconnect_min_ms: 100 reconnect_max_ms: 1000 max_message_bytes: 1048576 max_workers: 7 chunk_frames: "
      "9 "
      "lease_timeout_s: 60 }",
      "t");
  const NetworkConfig w = worker_network(cfg.network());
  EXPECT_EQ(w.heartbeat_interval_ms(), 200u);
  EXPECT_EQ(w.heartbeat_liveness(), 3u);
  EXPECT_EQ(w.reconnect_min_ms(), 100u);
  EXPECT_EQ(w.reconnect_max_ms(), 1000u);
  EXPECT_EQ(w.max_message_bytes(), 1048576u);
  // Whatever else NetworkConfig holds, now or later, stays on the learner.
  std::vector<const google::protobuf::FieldDescriptor*> set;
  w.GetReflection()->ListFields(w, &set);
  EXPECT_EQ(set.size(), 5u);
  EXPECT_FALSE(w.has_bind());
  EXPECT_EQ(silence_limit(w), std::chrono::milliseconds(600));
}

TEST(WorkerNetwork, TheFallbackIsTheSchemasDefaults) {
  const NetworkConfig none;  // what a worker uses before the learner's first heartbeat
  const NetworkConfig schema = parse_config_text("", "empty").network();
  EXPECT_EQ(none.heartbeat_interval_ms(), schema.heartbeat_interval_ms());
  EXPECT_EQ(none.heartbeat_liveness(), schema.heartbeat_liveness());
  EXPECT_EQ(none.max_message_bytes(), schema.max_message_bytes());
  EXPECT_EQ(check_worker_network(none), "");
  EXPECT_EQ(check_worker_network(worker_network(schema)), "");
}

TEST(WorkerNetwork, RefusesWhatAConfigFileWouldRefuseOnOneLine) {
  NetworkConfig fast;
  fast.set_heartbeat_interval_ms(5);  // below the schema's 10 ms
  const std::string e = check_worker_network(fast);
  EXPECT_NE(e.find("network.heartbeat_interval_ms"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  NetworkConfig inverted;
  inverted.set_reconnect_min_ms(5000);
  inverted.set_reconnect_max_ms(100);
  EXPECT_NE(check_worker_network(inverted).find("reconnect_min_ms"), std::string::npos);
}

TEST(WorkerNetwork, DescribesItselfForTheLog) {
  NetworkConfig n;
  n.set_heartbeat_interval_ms(200);
  n.set_heartbeat_liveness(3);
  EXPECT_EQ(describe_worker_network(n),
            "heartbeat 200 ms x 3, reconnect back-off 250-8000 ms, messages up to 67108864 bytes");
}
