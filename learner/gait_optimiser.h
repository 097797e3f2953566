// The gait search's second stage (docs/gait-search.md, "The optimiser: the same budget as PPO"): CMA-ES
// (cmaes.h) over the free parameters of job.gait_search, started from the first stage's best gait by return,
// one gait episode per candidate, until gait_search.optimiser.budget episodes have run.
//
// Bookkeeping only, no sockets: the job (gaits_job.cpp) leases the current generation's candidates and hands
// each result back with add(); a generation is told to CMA-ES once all its results are in, in ask order, so
// the candidates depend on the config and the results alone, never on the order episodes arrive in. A killed
// search is resumed by replay(): the rows of gaits.csv are told again generation by generation, which
// rebuilds the state exactly (the same build gives the same draws and the same eigendecompositions), and the
// rows are checked against the candidates they must be.
//
//   minimised:   f = -return for a gait that ran to its time limit; NaN (ranks last) for one that stopped
//                early or was abandoned, as pareto.h ranks only full-length gaits
//   candidates:  generation k (from 1), slot j: gait index first_index + (k - 1) lambda + j, gaits.csv stage
//                "cmaes k"; the last generation runs only the budget's remaining slots and is never told
//   parameters:  the free axes (max > min) in axis order A1..A4, omega, p1..p4, normalised to [0, 1]; a phase
//                on the full circle is periodic, every other axis a box (reflected at its ends)
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cmaes.h"
#include "config.pb.h"
#include "gait_sampler.h"
#include "gaits_csv.h"

namespace fishrl {

// Whether the search has an optimiser stage (gait_search.optimiser with a budget).
bool has_optimiser(const GaitSearch& s);

// The value CMA-ES minimises for a gait's result (see above).
double optimiser_fitness(const GaitResult& r);

// The optimiser's start among the first stage's results (nullptr entries are skipped): the best by return of
// those that ran to the time limit, ties to the first (pareto.h: best_gaits); nullptr when none did.
const GaitResult* optimiser_start(const std::vector<const GaitResult*>& first_stage);

class GaitOptimiser {
 public:
  // s: the search (its ranges and optimiser); first_index: the first candidate's gait index, after every
  // first-stage index (GaitList::listed); start: the first gait's parameters (the CMA-ES mean). Throws
  // std::invalid_argument when the search has no optimiser or no free parameter.
  GaitOptimiser(const GaitSearch& s, uint64_t first_index, const Gait& start);

  // The current generation's candidates (at most lambda; their stage is stage()), empty when done().
  const std::vector<Gait>& candidates() const { return candidates_; }
  bool has_result(size_t slot) const { return slot < told_.size() && told_[slot]; }
  // The result of candidate `slot` of the current generation (its gait must be that candidate's). Once every
  // slot has one, the generation is told and the next asked: returns true then. Throws std::logic_error for a
  // slot out of range or already given.
  bool add(size_t slot, const GaitResult& r);

  // The rows of an earlier run's optimiser (stage "cmaes K", any order) told again, generation by generation,
  // until one lacks a row: that generation's other candidates are then what remains to run. Returns how many
  // rows were used. Throws GaitsCsvError (naming `path` and the row) for a row that is not the candidate of
  // its index and stage: another gait_search (its ranges, its optimiser), other first-stage results, or
  // another build made them; or for rows beyond the budget or after a generation that is not complete.
  size_t replay(const std::vector<const GaitResult*>& rows, const std::string& path);

  // Budget used up, or CMA-ES stopped (cmaes.h's stop rules: the rest of the budget is not run).
  bool done() const { return candidates_.empty(); }
  uint32_t generation() const { return generation_; }  // the current one, from 1
  std::string stage() const { return optimiser_stage_tag(generation_); }
  uint32_t budget() const { return budget_; }
  uint64_t evaluations() const { return evaluations_; }  // results given so far
  int lambda() const { return cmaes_->lambda(); }
  int dimension() const { return int(free_.size()); }
  std::string free_names() const;  // "A1 A2 omega p3", say
  const Cmaes& cmaes() const { return *cmaes_; }
  CmaesStop stop_reason() const { return cmaes_->stop_reason(); }

 private:
  void next_generation();
  Gait gait_of(const Eigen::VectorXd& x, size_t slot) const;

  std::array<GaitAxis, 9> axes_;
  std::vector<int> free_;  // axis numbers of the free parameters
  Gait base_;              // every fixed parameter at its value
  uint64_t first_index_ = 0;
  uint32_t budget_ = 0;
  std::unique_ptr<Cmaes> cmaes_;
  uint32_t generation_ = 0;
  std::vector<Gait> candidates_;
  std::vector<double> f_;
  std::vector<bool> told_;
  uint64_t evaluations_ = 0;
};

}  // namespace fishrl
