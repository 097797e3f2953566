// How long the solver's OpenMP threads spin before they sleep: short, so that a run on cores shared with
// other work does not stall at every barrier (docs/cfd.md, "Threads on a busy machine").
#pragma once
#include <string>

namespace fishrl::cfd {

/// The GOMP_SPINCOUNT a multi-threaded solver run gets unless the user sets one (libgomp's own default is
/// 300000): measured on an idle 2-core VM as fast as the default, and 50x faster when the cores are busy.
inline constexpr const char* kSolverSpinCount = "3000";

/// short_openmp_spin(argv, threads): for threads > 1, when neither GOMP_SPINCOUNT nor OMP_WAIT_POLICY is set,
/// runs this program again (execv of /proc/self/exe, same arguments) with GOMP_SPINCOUNT = kSolverSpinCount,
/// since libgomp reads it once, when it is loaded. Returns when nothing was to be done, and if the exec fails
/// (after a warning on stderr: the run goes on with the default spin). Call it after the options are parsed
/// and before any other work.
void short_openmp_spin(char** argv, int threads);

/// openmp_spin_setting() = what sets the wait, for a log line: "GOMP_SPINCOUNT=3000",
/// "OMP_WAIT_POLICY=passive" or "libgomp's default spin".
std::string openmp_spin_setting();

}  // namespace fishrl::cfd
