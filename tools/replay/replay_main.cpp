// fishrl-replay FILE (--verify | --csv OUT | --to ENDPOINT [--workers N] [--rate HZ] [--loop]
//                                            [--server-key LEARNER.pub --key OWN.key])
#include <CLI/CLI.hpp>
#include <cstdlib>

#include "log.h"
#include "replay.h"

int main(int argc, char** argv) {
  CLI::App app{"fishrl-replay: read, check, export and replay capture files"};
  std::string file, csv;
  bool verify = false;
  fishrl::replay::FeedOptions feed;
  app.add_option("file", file, "capture file (RUN_DIR/capture.fishrec)")->required();
  app.add_flag("--verify", verify, "check every record; a torn tail is reported, corruption is an error");
  app.add_option("--csv", csv, "write one row per frame to this file ('-' for stdout)");
  app.add_option("--to", feed.endpoint, "learner endpoint to replay the captured episodes into");
  app.add_option("--workers", feed.workers, "replay as this many workers")->check(CLI::Range(1u, 1024u));
  app.add_option("--rate", feed.rate_hz, "frames per second per worker (0 = unlimited)")
      ->check(CLI::Range(0.0, 1e9));
  app.add_flag("--loop", feed.loop, "start over at the end of the capture");
  auto* sk =
      app.add_option("--server-key", feed.server_key_file, "CURVE: the learner's public key file (.pub)");
  auto* k = app.add_option("--key", feed.key_file,
                           "CURVE: this replayer's key pair (.key), allowed by the learner");
  sk->needs(k);
  k->needs(sk);
  CLI11_PARSE(app, argc, argv);
  fishrl::init_logging("replay");
  try {
    int rc = 0;
    if (verify) rc |= fishrl::replay::verify(file);
    if (!csv.empty()) rc |= fishrl::replay::export_csv(file, csv);
    if (!feed.endpoint.empty()) rc |= fishrl::replay::feed(file, feed);
    if (!verify && csv.empty() && feed.endpoint.empty()) {
      std::fprintf(stderr, "nothing to do: give --verify, --csv OUT or --to ENDPOINT\n");
      return 2;
    }
    return rc;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
