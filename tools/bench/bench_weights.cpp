// fishrl-bench weights: time from a new weights version to every connected worker holding it
// (verified by CRC and cached), for 2 and 8 real worker daemons over loopback.
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <random>
#include <thread>

#include "bench.h"
#include "config_load.h"
#include "crc32c.h"
#include "job.h"
#include "learner_daemon.h"
#include "worker_daemon.h"

namespace fs = std::filesystem;
using namespace fishrl;
using Clock = std::chrono::steady_clock;

namespace {

// Publishes a new version on request; runs no episodes.
class PublishJob final : public Job {
 public:
  std::string name() const override { return "publish"; }
  void poll(LeaseTable&, double) override {}
  void on_episode(CompletedEpisode&&) override {}
  void on_abandoned(const wire::EpisodeSpec&, const std::string&) override {}
  bool done() const override { return finished.load(); }
  const wire::Weights* weights(uint64_t v) const override {
    std::lock_guard lk(mu);
    return current.version() == v ? &current : nullptr;
  }
  uint64_t latest_weights_version() const override {
    std::lock_guard lk(mu);
    return current.version();
  }
  std::string status(double) const override { return "publishing"; }
  void publish(uint64_t v, size_t bytes) {
    std::string blob(bytes, '\0');
    std::mt19937 r{unsigned(v)};
    for (auto& c : blob) c = char(r());
    std::lock_guard lk(mu);
    current.set_version(v);
    current.set_blob(std::move(blob));
    current.set_crc32c(crc32c(current.blob()));
  }
  std::atomic<bool> finished{false};
  mutable std::mutex mu;
  wire::Weights current;
};

}  // namespace

FISHRL_BENCH(weights, "weights broadcast: new version -> every worker holds it, 2 and 8 workers") {
  spdlog::set_level(spdlog::level::warn);
  const fs::path dir = fs::temp_directory_path() / ("fishrl-bench-weights-" + std::to_string(getpid()));
  std::printf("%-8s %10s %8s %12s %12s %12s\n", "workers", "blob_KiB", "reps", "min_ms", "median_ms",
              "max_ms");
  for (int nw : {2, 8}) {
    for (size_t kib : {32, 512, 4096}) {
      RunConfig cfg =
          parse_config_text("network { heartbeat_interval_ms: 200 } learner { capture: false }", "bench");
      const std::string ep = "tcp://127.0.0.1:" + std::to_string(42000 + nw * 10 + int(kib % 7));
      cfg.mutable_network()->set_bind(ep);
      auto job_owner = std::make_unique<PublishJob>();
      PublishJob* job = job_owner.get();
      LearnerDaemon daemon(cfg, (dir / "run").string(), std::move(job_owner));
      std::thread lt([&] { daemon.run(); });
      while (daemon.endpoint().empty()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      std::mutex mu;
      std::map<uint64_t, std::pair<int, Clock::time_point>> got;  // version -> (count, last arrival)
      std::vector<std::unique_ptr<WorkerDaemon>> workers;
      std::vector<std::thread> wt;
      for (int i = 0; i < nw; ++i) {
        WorkerOptions o;
        o.endpoint = ep;
        o.id = "bw" + std::to_string(i);
        o.on_weights = [&](uint64_t v) {
          std::lock_guard lk(mu);
          auto& g = got[v];
          ++g.first;
          g.second = Clock::now();
        };
        workers.push_back(std::make_unique<WorkerDaemon>(o));
      }
      for (auto& w : workers) wt.emplace_back([&w] { w->run(); });
      std::this_thread::sleep_for(std::chrono::milliseconds(500));  // all registered
      std::vector<double> ms;
      const int reps = 15;
      for (int r = 1; r <= reps; ++r) {
        const auto t0 = Clock::now();
        job->publish(r, kib * 1024);
        while (true) {
          {
            std::lock_guard lk(mu);
            if (got[r].first >= nw) {
              ms.push_back(std::chrono::duration<double, std::milli>(got[r].second - t0).count());
              break;
            }
          }
          std::this_thread::sleep_for(std::chrono::microseconds(200));
          if (Clock::now() - t0 > std::chrono::seconds(20)) break;
        }
      }
      for (auto& w : workers) w->stop();
      for (auto& t : wt) t.join();
      job->finished = true;
      lt.join();
      std::sort(ms.begin(), ms.end());
      if (ms.empty()) {
        std::printf("%-8d %10zu  no version reached every worker\n", nw, kib);
        continue;
      }
      std::printf("%-8d %10zu %8zu %12.2f %12.2f %12.2f\n", nw, kib, ms.size(), ms.front(), ms[ms.size() / 2],
                  ms.back());
    }
  }
  std::printf("includes the learner's tick (<= 50 ms) that notices the new version\n");
  fs::remove_all(dir);
  return 0;
}
