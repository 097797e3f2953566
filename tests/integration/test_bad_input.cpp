// Bad input against the real daemons over loopback: a learner fed garbage keeps serving and loses no
// accepted data; a worker fed garbage leases answers with Errors and stays up.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>
#include <zmq.hpp>

#include "wire.h"

using namespace fishrl;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  pid_t pid = fork();
  if (pid == 0) {
    FILE* f = std::fopen(log.c_str(), "w");
    dup2(fileno(f), 1);
    dup2(fileno(f), 2);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

std::string read_file(const std::string& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

bool wait_exit(pid_t pid, int* status, std::chrono::seconds limit) {
  auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (waitpid(pid, status, WNOHANG) == pid) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

std::string enc(wire::Envelope e) {
  e.set_protocol_version(kProtocolVersion);
  return e.SerializeAsString();
}

struct TempDir {
  fs::path p = fs::temp_directory_path() / ("fishrl-bad-" + std::to_string(getpid()));
  TempDir() { fs::create_directories(p); }
  ~TempDir() { fs::remove_all(p); }
};

// Below Linux's ephemeral port range (32768-60999), so no outgoing connection of another test holds it.
int free_port() { return 24000 + int(getpid() % 8000); }

}  // namespace

TEST(BadInput, LearnerKeepsServingAndLosesNothing) {
  TempDir dir;
  const std::string ep = "tcp://127.0.0.1:" + std::to_string(free_port());
  const std::string cfg = std::string(FISHRL_SOURCE_DIR) + "/deploy/configs/pendulum-test.pbtxt";
  const std::string bin = FISHRL_BIN_DIR;
  pid_t learner =
      spawn({bin + "/fishrl-learner", "--config", cfg, "--run-dir", (dir.p / "run").string(), "--bind", ep},
            (dir.p / "learner.log").string());
  for (int i = 0;
       i < 100 && read_file((dir.p / "learner.log").string()).find("listening") == std::string::npos; ++i)
    std::this_thread::sleep_for(100ms);

  // Hostile peers first, then an honest worker while the hostility goes on.
  zmq::context_t ctx(1);
  std::mt19937_64 rng(7);
  auto hostile_burst = [&](int n) {
    for (int i = 0; i < n; ++i) {
      zmq::socket_t s(ctx, zmq::socket_type::dealer);
      s.set(zmq::sockopt::linger, 200);
      s.set(zmq::sockopt::routing_id, "evil-" + std::to_string(rng() % 1000));
      s.connect(ep);
      std::string bytes;
      switch (i % 6) {
        case 0:
          bytes.resize(rng() % 500);
          for (auto& c : bytes) c = char(rng());
          break;
        case 1: {
          wire::Envelope e;
          e.mutable_hello()->set_worker_id("x");
          bytes = enc(e);
          bytes.resize(bytes.size() / 2);
          break;
        }
        case 2: {
          wire::Envelope e;
          e.mutable_hello()->set_worker_id("v");
          e.set_protocol_version(99);
          bytes = e.SerializeAsString();
          break;
        }
        case 3:
          bytes.assign(70 << 20, 'z');
          break;  // oversized: beyond network.max_message_bytes
        case 4: {
          wire::Envelope h;
          h.mutable_hello()->set_worker_id("nan");
          s.send(zmq::buffer(enc(h)));
          wire::Envelope e;
          auto* c = e.mutable_chunk();
          c->set_episode_id(1);
          c->set_lease_id(1);
          c->add_frames()->add_obs(NAN);
          bytes = enc(e);
          break;
        }
        default: {
          wire::Envelope e;
          e.mutable_summary()->set_episode_id(rng() % 20 + 1);
          e.mutable_summary()->set_lease_id(rng() % 20 + 1);
          bytes = enc(e);
        }
      }
      s.send(zmq::buffer(bytes), zmq::send_flags::dontwait);
      // A flood of Hellos from distinct ids.
      for (int k = 0; k < 20; ++k) {
        zmq::socket_t f(ctx, zmq::socket_type::dealer);
        f.set(zmq::sockopt::linger, 100);
        f.set(zmq::sockopt::routing_id, "flood-" + std::to_string(i) + "-" + std::to_string(k));
        f.connect(ep);
        wire::Envelope h;
        h.mutable_hello()->set_worker_id("flood");
        f.send(zmq::buffer(enc(h)), zmq::send_flags::dontwait);
      }
    }
  };
  hostile_burst(24);
  pid_t worker =
      spawn({bin + "/fishrl-worker", "--connect", ep, "--id", "honest"}, (dir.p / "worker.log").string());
  hostile_burst(24);
  int status = 0;
  const bool exited = wait_exit(learner, &status, 120s);
  if (!exited) kill(learner, SIGKILL);
  kill(worker, SIGKILL);
  waitpid(worker, nullptr, 0);
  const std::string log = read_file((dir.p / "learner.log").string());
  ASSERT_TRUE(exited) << log.substr(log.size() > 3000 ? log.size() - 3000 : 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  // All 20 episodes accepted, each once.
  std::ifstream csv((dir.p / "run" / "episodes.csv").string());
  std::string line;
  std::getline(csv, line);
  std::set<std::string> ids;
  int rows = 0;
  while (std::getline(csv, line)) ++rows, ids.insert(line.substr(0, line.find(',')));
  EXPECT_EQ(rows, 20);
  EXPECT_EQ(ids.size(), 20u);
  // Each fault kind was logged, with the peer, and the log did not flood.
  EXPECT_NE(log.find("unparseable protobuf"), std::string::npos);
  EXPECT_NE(log.find("wrong protocol version"), std::string::npos);
  EXPECT_NE(log.find("non-finite values"), std::string::npos);
  size_t lines = std::count(log.begin(), log.end(), '\n');
  EXPECT_LT(lines, 2000u) << "log flooded";
}

TEST(BadInput, WorkerAnswersGarbageLeasesWithErrorsAndStaysUp) {
  TempDir dir;
  const std::string ep = "tcp://127.0.0.1:" + std::to_string(free_port() + 1);
  zmq::context_t ctx(1);
  zmq::socket_t router(ctx, zmq::socket_type::router);
  router.set(zmq::sockopt::linger, 0);
  router.bind(ep);
  pid_t worker = spawn({std::string(FISHRL_BIN_DIR) + "/fishrl-worker", "--connect", ep, "--id", "w"},
                       (dir.p / "worker.log").string());
  EnvelopeWriter w;
  auto recv_until = [&](auto pred, std::chrono::seconds limit) -> std::optional<wire::Envelope> {
    auto until = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < until) {
      zmq::pollitem_t it[] = {{router.handle(), 0, ZMQ_POLLIN, 0}};
      zmq::poll(it, 1, 100ms);
      if (!(it[0].revents & ZMQ_POLLIN)) continue;
      zmq::message_t id, body;
      (void)router.recv(id);
      (void)router.recv(body);
      wire::Envelope e;
      if (e.ParseFromArray(body.data(), int(body.size())) && pred(e)) return e;
    }
    return std::nullopt;
  };
  auto send = [&](const std::string& bytes) {
    router.send(zmq::buffer(std::string("w")), zmq::send_flags::sndmore);
    router.send(zmq::buffer(bytes));
  };
  // Answer the Hello as a learner does: a worker asks for work only after the learner's first heartbeat.
  ASSERT_TRUE(recv_until([](auto& e) { return e.has_hello(); }, 20s));
  wire::Envelope answer;
  answer.mutable_heartbeat();
  send(w.encode(answer));
  ASSERT_TRUE(recv_until([](auto& e) { return e.has_ready(); }, 20s));
  send("\x01\x02garbage");
  auto err = recv_until([](auto& e) { return e.has_error(); }, 10s);
  ASSERT_TRUE(err);
  EXPECT_EQ(err->error().code(), wire::Error::BAD_MESSAGE);
  wire::Envelope bad;
  bad.mutable_lease()->set_lease_id(5);  // no spec
  send(w.encode(bad));
  err = recv_until([](auto& e) { return e.has_error(); }, 10s);
  ASSERT_TRUE(err);
  EXPECT_EQ(err->error().code(), wire::Error::BAD_LEASE);
  EXPECT_EQ(err->error().lease_id(), 5u);
  // An env the worker cannot build: an Error naming the lease, and the worker stays up.
  wire::Envelope noenv;
  noenv.mutable_lease()->set_lease_id(6);
  noenv.mutable_lease()->mutable_spec()->set_episode_id(3);
  noenv.mutable_lease()->mutable_spec()->mutable_policy()->mutable_fixed();
  send(w.encode(noenv));
  err = recv_until([](auto& e) { return e.has_error() && e.error().lease_id() == 6; }, 10s);
  ASSERT_TRUE(err);
  // A good lease afterwards runs to its summary.
  wire::Envelope good;
  auto* l = good.mutable_lease();
  l->set_lease_id(7);
  l->mutable_spec()->set_episode_id(4);
  l->mutable_spec()->set_attempt(1);
  l->mutable_spec()->mutable_env()->mutable_pendulum();
  l->mutable_spec()->mutable_env()->set_max_steps(30);
  l->mutable_spec()->mutable_policy()->mutable_fixed();
  l->mutable_spec()->set_chunk_frames(10);
  send(w.encode(good));
  auto sum = recv_until([](auto& e) { return e.has_summary(); }, 20s);
  ASSERT_TRUE(sum);
  EXPECT_EQ(sum->summary().steps(), 30u);
  EXPECT_EQ(sum->summary().chunks(), 3u);
  EXPECT_EQ(kill(worker, 0), 0) << "worker died";
  kill(worker, SIGTERM);
  int status = 0;
  EXPECT_TRUE(wait_exit(worker, &status, 10s));
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}
