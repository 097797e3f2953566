// A finished gait search read for another reward preference: env.fish.alpha and beta weigh only the thrust
// and work terms of each step's reward (worker/fish/reward.h), so an episode's return under any (alpha, beta)
// follows from its return and the sums of those two terms, which every captured frame carries. The motion,
// the flow and the early stops do not depend on them, so the search need not run again.
#pragma once
#include <cstdint>
#include <string>

#include "capture_episodes.h"
#include "config.pb.h"
#include "gaits_csv.h"

namespace fishrl {

struct Preference {
  double alpha = 1, beta = 1;
  bool operator==(const Preference&) const = default;
};
Preference preference_of(const EnvConfig& env);

// Sums of an episode's frames' thrust and work terms, in reward units (each as recorded: float).
struct RewardTermSums {
  double thrust = 0, work = 0;
};
RewardTermSums reward_term_sums(const CapturedEpisode& e);

// The return under `to` of an episode whose return under `from` is `ret`. Throws std::invalid_argument when
// `to` weighs a term that `from` recorded with weight 0 (its value is then unknown).
double rescored_return(double ret, const RewardTermSums& sums, Preference from, Preference to);

// Rewrites every frame's reward, thrust and work terms for `to` (as rescored_return does the return).
void rescore_frames(CapturedEpisode& e, Preference from, Preference to);

// Whether two envs are the same but for env.fish.alpha and beta.
bool same_env_but_preference(const EnvConfig& a, const EnvConfig& b);

// DIR/gaits.csv as the preference of `env` ranks it. When the search (DIR/config.pbtxt) ran the same env but
// for alpha and beta, and with another preference, every row's return is recomputed from DIR/capture.fishrec
// (`rescored` is then set and `note` says so); otherwise the rows are as written. Throws GaitsCsvError,
// naming what to do, when a return must be recomputed and cannot (no capture, a gait's episode missing from
// it, a term weighed 0).
struct SearchForPreference {
  GaitsCsv csv;
  bool rescored = false;
  Preference search, now;
  std::string note;
};
SearchForPreference read_search_for(const std::string& dir, const EnvConfig& env);

}  // namespace fishrl
