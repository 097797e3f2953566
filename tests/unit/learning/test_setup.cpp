// One thread for LibTorch and OpenBLAS in every learning test process (the machine is shared).
#include <cstdlib>

#include "policy_runtime.h"

namespace {
const bool kOneThread = [] {
  setenv("OPENBLAS_NUM_THREADS", "1", 1);
  fishrl::policy::set_torch_threads(1);
  return true;
}();
}  // namespace
