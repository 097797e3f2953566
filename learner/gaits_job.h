// GAITS: the brute-force search over trig gaits (docs/gait-search.md). One episode per gait of
// job.gait_search, leased through the LeaseTable like every job (a lost worker's gait is reissued); each
// finished gait is a row of RUN_DIR/gaits.csv (appended, flushed; a gait whose episode was abandoned gets a
// row with early_stop "abandoned: REASON" and NaN coefficients), and RUN_DIR/pareto.csv holds the C_T-eta
// front (rewritten every gait_search.pareto_every_s and at the end). The capture holds every gait's frames
// for BC (job.bc_gait_run). With gait_search.optimiser, CMA-ES follows from the best gait by return
// (gait_optimiser.h), each generation's candidates leased at once, its rows tagged "cmaes K" in gaits.csv.
// A search resumes by itself: gaits already in gaits.csv are not run again, and the optimiser's rows are told
// again to rebuild its state.
#pragma once
#include <memory>
#include <string>

#include "job.h"

namespace fishrl {

// Throws std::runtime_error (GaitsCsvError) when RUN_DIR/gaits.csv was made by another search or env.
std::unique_ptr<Job> make_gaits_job(const RunConfig& cfg, const std::string& run_dir);

}  // namespace fishrl
