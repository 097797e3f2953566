// A solver run on several threads restarts once with a short OpenMP spin, unless the user chose the wait
// (cfd/openmp_spin.h; docs/cfd.md, "Threads on a busy machine").
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>

namespace {
// The probe's one line, run under `env ENV` (ENV: assignments and -u NAME).
std::string probe(const std::string& env, int threads) {
  const std::string cmd = "env -u GOMP_SPINCOUNT -u OMP_WAIT_POLICY -u FISHRL_PROBE_RUNS " + env + " " +
                          std::string(FISHRL_TEST_DIR) + "/openmp_spin_probe " + std::to_string(threads);
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return "popen failed";
  std::array<char, 256> buf{};
  std::string out;
  while (fgets(buf.data(), int(buf.size()), p)) out += buf.data();
  pclose(p);
  return out;
}
}  // namespace

TEST(OpenMpSpin, SeveralThreadsRestartOnceWithTheShortSpin) {
  EXPECT_EQ(probe("", 2), "runs=2 spin=3000\n");
  EXPECT_EQ(probe("", 8), "runs=2 spin=3000\n");
}

TEST(OpenMpSpin, OneThreadAndTheUsersOwnChoiceAreLeftAlone) {
  EXPECT_EQ(probe("", 1), "runs=1 spin=-\n");
  EXPECT_EQ(probe("GOMP_SPINCOUNT=77", 2), "runs=1 spin=77\n");
  EXPECT_EQ(probe("OMP_WAIT_POLICY=passive", 2), "runs=1 spin=-\n");
}
