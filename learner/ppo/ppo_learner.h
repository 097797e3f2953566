// PpoLearner: the learning side of a run behind a LibTorch-free header (the learner's jobs include this).
//
//   PpoLearner L({.policy = cfg.policy(), .ppo = cfg.ppo(), .bc = bc, .obs_dim = 20, .act_dim = 4,
//                 .low = shape.low, .high = shape.high, .seed = cfg.seed(),     // shape:
//                 env_shape(cfg.env()) .total_steps = cfg.job().total_steps()});
//   if (resume) extras = L.load_checkpoint(run_dir);         // latest ckpt_* in run_dir, or a file
//   broadcast(L.version(), L.weights_blob());                // workers: PolicyRuntime::from_blob
//   loop: collect frames acted by L.version() into Trajectory fragments -> auto st =
//   L.update(std::move(batch));
//         csv.row(st.named()); tb.scalars(st.named(), st.global_step); broadcast(L.version(),
//         L.weights_blob()); every N: L.save_checkpoint(run_dir, mean_return, extras, keep_last);
//
// Threads: one thread at a time may call the mutating methods (update, bc_fit, save/load_checkpoint) and
// weights_blob / evaluate / flat_state; version() and counters() are safe from any thread at any time (they
// read a snapshot taken when the counters change), e.g. while update() runs on a training thread.
// LibTorch threads: policy::set_torch_threads (policy_runtime.h).
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config.pb.h"
#include "trajectory.h"
#include "update_stats.h"

namespace fishrl::ppo {

struct LearnerOptions {
  PolicyConfig policy;
  PpoConfig ppo;
  BcConfig bc;
  int obs_dim = 0, act_dim = 0;
  std::vector<float> low, high;   // action box
  uint64_t seed = 1;              // initial weights and minibatch permutations
  uint64_t total_steps = 200000;  // the learning-rate schedule anneals over this many frames
};

class PpoLearner {
 public:
  explicit PpoLearner(const LearnerOptions& opt);  // throws std::invalid_argument on a bad config
  ~PpoLearner();
  PpoLearner(const PpoLearner&) = delete;
  PpoLearner& operator=(const PpoLearner&) = delete;

  // Current weights (with the observation normaliser) as a self-checking blob for PolicyRuntime::from_blob.
  std::string weights_blob() const;
  uint64_t version() const;  // bumped by every update, bc_fit and load_checkpoint changes it to the saved one
  std::string architecture() const;

  // One PPO iteration on these fragments (any order; fragments of one episode in time order). Steps, in
  // order: bootstrap values V(next_obs) with the current weights; reward scaling (norm_reward); GAE per
  // fragment; learning rate 1 - global_step / total_steps (floored); ppo_update; then the observation
  // normaliser takes in the new observations (norm_obs) so the next weights carry it; iteration, global_step,
  // version advance. Throws std::invalid_argument on inconsistent fragments (sizes, missing next_obs) before
  // changing anything.
  UpdateStats update(std::vector<Trajectory>&& batch);

  // Behaviour cloning on reference fragments (their `action` rows are the targets): the observation
  // normaliser takes in all their observations, cfg.bc.heldout_fraction of the fragments (seeded shuffle) are
  // held out, then bc_fit (bc.h) and log-std := bc.log_std_after. version advances.
  BcStats bc_fit(const std::vector<Trajectory>& reference);

  // Writes DIR/ckpt_<iteration>.fishckpt atomically, and DIR/best.fishckpt when metric beats the best so far;
  // keeps the newest keep_last ckpt_* files. extras: the caller's own state (binary-safe), returned by load.
  std::string save_checkpoint(const std::string& dir, std::optional<double> metric = std::nullopt,
                              const std::map<std::string, std::string>& extras = {}, uint32_t keep_last = 3);
  // dir_or_file: a run directory (its latest ckpt_*) or a checkpoint file. Restores weights, optimizer,
  // normalisers, generator, counters exactly. Throws std::runtime_error (no checkpoint, corrupt, other arch).
  std::map<std::string, std::string> load_checkpoint(const std::string& dir_or_file);

  struct Counters {
    uint64_t iteration = 0, global_step = 0, version = 0;
    bool has_best = false;
    double best_metric = 0;
  };
  Counters counters() const;

  // Learner-side evaluation of one fragment (rows in order, history as context): the deterministic actions
  // (squash(mean), in the box) and values. For tests and evaluation; uses the current weights.
  // The log-prob of every frame's raw_action under the current weights, computed as the update computes it
  // (windows or segments); in frame order. For tests: with the acting weights it equals the stored log_prob.
  std::vector<float> log_probs(const std::vector<Trajectory>& batch) const;
  void evaluate(const Trajectory& t, std::vector<float>* mean_actions, std::vector<float>* values) const;
  // All parameters and buffers, flattened in a fixed order (for tests).
  std::vector<float> flat_state() const;
  double log_std_mean() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fishrl::ppo
