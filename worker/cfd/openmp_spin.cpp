#include "cfd/openmp_spin.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace fishrl::cfd {

void short_openmp_spin(char** argv, int threads) {
  if (threads <= 1 || std::getenv("GOMP_SPINCOUNT") || std::getenv("OMP_WAIT_POLICY")) return;
  if (setenv("GOMP_SPINCOUNT", kSolverSpinCount, 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Only a failed exec returns: go on as we are (the variable set now no longer reaches libgomp).
  const int err = errno;
  unsetenv("GOMP_SPINCOUNT");
  std::fprintf(stderr,
               "warning: could not restart with GOMP_SPINCOUNT=%s (%s); the solver threads keep "
               "libgomp's long spin, which is slow on busy cores\n",
               kSolverSpinCount, std::strerror(err));
}

std::string openmp_spin_setting() {
  if (const char* s = std::getenv("GOMP_SPINCOUNT")) return std::string("GOMP_SPINCOUNT=") + s;
  if (const char* w = std::getenv("OMP_WAIT_POLICY")) return std::string("OMP_WAIT_POLICY=") + w;
  return "libgomp's default spin";
}

}  // namespace fishrl::cfd
