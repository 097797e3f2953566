// The evaluation job: deterministic (mean-action) episodes of one checkpoint, reported as JSON
// (eval_report.h) or to a caller.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "job.h"

namespace fishrl {

// What a caller hears when an evaluation ends: the summaries, and the failure (empty if every episode ran).
using EvalDone = std::function<void(const std::vector<wire::EpisodeSummary>&, const std::string& failure)>;

// Runs `episodes` deterministic episodes of the checkpoint and prints one JSON object with their returns and
// physics to stdout when done; if any was abandoned, the JSON names them and says the evaluation failed, and
// so does the learner's exit code. With `on_done`, the summaries and the failure go to it (on shutdown)
// instead.
std::unique_ptr<Job> make_eval_job(const RunConfig& cfg, const std::string& checkpoint, uint32_t episodes,
                                   EvalDone on_done = {});

}  // namespace fishrl
