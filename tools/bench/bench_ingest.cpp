// fishrl-bench ingest: frames per second one learner accepts (decode, lease checks, capture append),
// fed by 1, 2 and 4 `fishrl-replay --to` processes over loopback with 20-float observations; each with plain
// TCP and with CURVE (network.curve: encryption and the ZAP check), the cost as a ratio of the two.
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "bench.h"
#include "capture.h"
#include "config_load.h"
#include "curve_keys.h"
#include "job.h"
#include "learner_daemon.h"

namespace fs = std::filesystem;
using namespace fishrl;

namespace {

std::string self_dir() { return fs::read_symlink("/proc/self/exe").parent_path().string(); }

void make_capture(const std::string& path, int episodes, int steps, int chunk) {
  fs::remove(path);
  CaptureWriter w(path);
  for (int e = 1; e <= episodes; ++e) {
    int idx = 0;
    for (int s0 = 0; s0 < steps; s0 += chunk) {
      capture::Record r;
      auto* c = r.mutable_chunk();
      c->set_episode_id(e);
      c->set_attempt(1);
      c->set_chunk_index(idx++);
      for (int s = s0; s < std::min(steps, s0 + chunk); ++s) {
        auto* f = c->add_frames();
        f->set_step(s);
        for (int k = 0; k < 20; ++k) f->add_obs(0.01f * k + s);
        for (int k = 0; k < 4; ++k) f->add_action(0.001f * k);
        for (int k = 0; k < 4; ++k) f->add_raw_action(0.001f * k);
        f->set_log_prob(-1.f);
        f->set_value(0.5f);
        f->set_reward(-0.25f);
        f->set_truncated(s == steps - 1);
        if (s == steps - 1)
          for (int k = 0; k < 20; ++k) f->add_next_obs(0.f);
      }
      w.append(r);
    }
    capture::Record sr;
    auto* s = sr.mutable_summary();
    s->set_episode_id(e);
    s->set_attempt(1);
    s->set_steps(steps);
    s->set_chunks(idx);
    w.append(sr);
  }
}

}  // namespace

FISHRL_BENCH(ingest, "learner ingest: frames/s accepted from 1, 2, 4 replay processes (20-float obs)") {
  spdlog::set_level(spdlog::level::warn);
  const fs::path dir = fs::temp_directory_path() / ("fishrl-bench-ingest-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const int steps = 200, chunk = args.empty() ? 50 : std::stoi(args[0]);
  const int episodes_per_run = 1500;  // 300k frames
  const std::string cap = (dir / "source.fishrec").string();
  make_capture(cap, 200, steps, chunk);
  std::printf("learner ingest, %d-step episodes in chunks of %d frames, 20-float obs, capture on\n", steps,
              chunk);
  // CURVE keys for the learner and the replayers (one pair for all of them: ZAP checks it every connection).
  const std::string keys = (dir / "keys").string();
  write_curve_key_files(keys, "learner", generate_curve_key_pair());
  write_curve_key_files(keys, "replay", generate_curve_key_pair());
  std::printf("%-10s %-6s %12s %10s %14s %16s %14s %12s\n", "replayers", "curve", "frames", "wall_s",
              "frames/s", "loop cpu_s", "process cpu_s", "cpu ratio");
  for (int n : {1, 2, 4}) {
    double cpu_plain = 0;
    for (bool curve : {false, true}) {
      RunConfig cfg = parse_config_text(
          "name: \"bench\" network { heartbeat_interval_ms: 1000 chunk_frames: " + std::to_string(chunk) +
              " } env { pendulum {} max_steps: 200 } job { episodes: " + std::to_string(episodes_per_run) +
              " }",
          "bench");
      const std::string ep = "tcp://127.0.0.1:" + std::to_string(41000 + 10 * n + curve);
      cfg.mutable_network()->set_bind(ep);
      if (curve) {
        cfg.mutable_network()->mutable_curve()->set_secret_key_file(keys + "/learner.key");
        cfg.mutable_network()->mutable_curve()->set_allowed_keys_file(keys + "/replay.pub");
      }
      LearnerDaemon daemon(cfg, (dir / ("run" + std::to_string(n) + (curve ? "c" : ""))).string(),
                           make_rollout_job(cfg));
      timespec c0{}, c1{}, p0{}, p1{};
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &p0);  // + ZeroMQ's I/O thread, where CURVE's crypto runs
      std::thread lt([&] {
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
        daemon.run();
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
      });
      while (daemon.endpoint().empty()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      const auto t0 = std::chrono::steady_clock::now();
      std::vector<pid_t> kids;
      for (int i = 0; i < n; ++i) {
        pid_t p = fork();
        if (p == 0) {
          const std::string exe = self_dir() + "/fishrl-replay", sk = keys + "/learner.pub",
                            k = keys + "/replay.key";
          if (curve)
            execl(exe.c_str(), exe.c_str(), cap.c_str(), "--to", ep.c_str(), "--workers", "1", "--loop",
                  "--server-key", sk.c_str(), "--key", k.c_str(), nullptr);
          else
            execl(exe.c_str(), exe.c_str(), cap.c_str(), "--to", ep.c_str(), "--workers", "1", "--loop",
                  nullptr);
          _exit(127);
        }
        kids.push_back(p);
      }
      lt.join();
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &p1);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (pid_t p : kids) {
        kill(p, SIGTERM);
        waitpid(p, nullptr, 0);
      }
      const double cpu = (c1.tv_sec - c0.tv_sec) + 1e-9 * (c1.tv_nsec - c0.tv_nsec);
      const double pcpu = (p1.tv_sec - p0.tv_sec) + 1e-9 * (p1.tv_nsec - p0.tv_nsec);
      const double frames = double(episodes_per_run) * steps;
      if (!curve) cpu_plain = pcpu;
      std::printf("%-10d %-6s %12.0f %10.2f %14.0f %16.2f %14.2f %12s\n", n, curve ? "on" : "off", frames,
                  wall, frames / wall, cpu, pcpu,
                  curve && cpu_plain > 0 ? fmt::format("{:.2f}", pcpu / cpu_plain).c_str() : "");
    }
  }
  std::printf(
      "loop cpu_s: the learner's event loop; process cpu_s: + ZeroMQ's I/O thread (CURVE's encryption); cpu "
      "ratio: process CPU with CURVE / without. The replayers share the same 2 cores.\n");
  fs::remove_all(dir);
  return 0;
}
