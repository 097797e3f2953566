// A run directory belongs to one run. A learner refuses a directory that already holds a run unless told to
// continue it (--resume), so the same command run twice cannot append a second run to the first one's
// capture.fishrec and episodes.csv. The gait search is the exception: rerun on a directory of a gait search
// it is that search continuing (gaits.csv skips finished gaits, GaitsJob refuses a changed search or env),
// as docs/gait-search.md promises.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "config.pb.h"

namespace fishrl {

// A run directory that may not be used as asked; the message is one line naming the directory and the flag.
struct RunDirError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The files in `dir` that only a learner writes (config.pbtxt, episodes.csv, capture.fishrec), empty if
// none: they make a directory hold a run. A launcher's own files (logs/, a study's config copy) do not.
std::vector<std::string> run_files_in(const std::string& dir);

// How a learner was asked to use its run directory.
enum class RunStart {
  kNew,     // a new run: refused if `dir` holds one, unless both are the same gait search
  kResume,  // continue the run in `dir` (or start it there, if it holds none yet): refused for jobs that
            // cannot continue (ROLLOUT, BC)
  kEval,    // an evaluation (--eval) of its own: refused if `dir` holds a run
};

// Throws RunDirError when `cfg`'s job may not use `dir` as `how` says.
void check_run_dir(const std::string& dir, const RunConfig& cfg, RunStart how);

}  // namespace fishrl
