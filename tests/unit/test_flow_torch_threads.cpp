// The flow solver's threads (OpenMP, FlowParams::threads) beside LibTorch's. A worker sets LibTorch and
// OpenBLAS to one thread (init_worker_threads -> policy::set_torch_threads(1, 1)); with the Debian LibTorch
// that is OpenMP's own setting (omp_set_num_threads). A flow on two threads must not change it, and it must
// not cap the flow: each solver loop asks for its team explicitly (num_threads), never through that setting.
#include <gtest/gtest.h>
#include <omp.h>
#include <time.h>
#include <torch/torch.h>

#include <memory>

#include "cfd/flow.h"
#include "policy_runtime.h"

using namespace fishrl;

namespace {
double cpu_s(clockid_t id) {
  timespec ts;
  clock_gettime(id, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
}  // namespace

TEST(FlowThreadsAndTorch, TwoFlowThreadsLeaveLibTorchOnOneAndAreNotCappedByIt) {
  policy::set_torch_threads(1, 1);
  ASSERT_EQ(torch::get_num_threads(), 1);
  const int omp_before = omp_get_max_threads();
  cfd::FlowParams p;
  p.nx = 256, p.ny = 128;
  p.cells_per_length = 32;
  p.nu = 1.0 / 1000;
  p.threads = 2;
  cfd::Flow flow(p, cfd::make_fixed_circle({2.0, 2.0}, 1.0));
  const double process0 = cpu_s(CLOCK_PROCESS_CPUTIME_ID), thread0 = cpu_s(CLOCK_THREAD_CPUTIME_ID);
  for (int n = 0; n < 5; ++n) ASSERT_EQ(flow.step(flow.cfl_dt()), cfd::FlowStatus::Ok);
  const double process = cpu_s(CLOCK_PROCESS_CPUTIME_ID) - process0;
  const double mine = cpu_s(CLOCK_THREAD_CPUTIME_ID) - thread0;
  // The other thread did its share of the work (idle LibTorch and OpenBLAS threads take no CPU).
  std::printf("CPU s: this thread %.4f, the process %.4f\n", mine, process);
  EXPECT_GT(process - mine, 0.2 * mine);
  EXPECT_EQ(torch::get_num_threads(), 1);
  EXPECT_EQ(omp_get_max_threads(), omp_before);
  // And a one-thread LibTorch op still runs (the flow's pool does not disturb LibTorch's).
  const auto a = torch::ones({64, 64});
  EXPECT_FLOAT_EQ(torch::mm(a, a).sum().item<float>(), 64.f * 64.f * 64.f);
}
