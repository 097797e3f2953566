// RUN_DIR/gaits.csv: one row per finished gait, appended and flushed as each arrives, read back to resume a
// search and to pick the gaits BC trains on. Numbers are written in their shortest exact form, so a row read
// back has the parameters it was written with. The last column, `stage`, says which stage ran the gait: the
// first stage's method ("grid", "sobol", "halton") or the optimiser's generation ("cmaes 3"); a file from
// before that column (kGaitsCsvHeaderV1) reads with every row in the first stage.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "gait_sampler.h"
#include "pareto.h"

namespace fishrl {

inline constexpr const char* kGaitsCsvHeader =
    "index,A1,A2,A3,A4,omega,p1,p2,p3,p4,ct,cl,cp,eta,st,return,steps,early_stop,episode_id,stage";
// The header before the stage column: still read.
inline constexpr const char* kGaitsCsvHeaderV1 =
    "index,A1,A2,A3,A4,omega,p1,p2,p3,p4,ct,cl,cp,eta,st,return,steps,early_stop,episode_id";

// The stage column. A first-stage row carries its method's name in lower case, an optimiser row "cmaes K"
// for its generation K (from 1).
std::string first_stage_tag(GaitSearch::Method m);
std::string optimiser_stage_tag(uint32_t generation);
// K of "cmaes K"; 0 for any other stage (the first).
uint32_t optimiser_generation(const std::string& stage);

struct GaitResult {
  Gait gait;
  double ct = 0, cl = 0, cp = 0, eta = 0, st = 0, ret = 0;
  uint32_t steps = 0;
  std::string early_stop;   // empty when the episode ran to its time limit
  uint64_t episode_id = 0;  // in the run directory's capture.fishrec
  std::string stage;        // "sobol", "cmaes 3", ...; empty in a file from before the column
  int line = 0;             // 1-based line in the file it was read from (0 if not read)
  GaitPerformance performance() const;
  bool from_optimiser() const { return optimiser_generation(stage) > 0; }
};

// A damaged gaits.csv: the message names the file and line and says what to do.
struct GaitsCsvError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One CSV line (no newline) for a result; commas and line breaks in early_stop become ';' and ' '.
std::string gaits_csv_row(const GaitResult& r);

struct GaitsCsv {
  std::vector<GaitResult> rows;
  uint64_t complete_bytes = 0;  // length of the file up to the end of its last complete line
  bool torn_tail = false;  // the file ended inside a line (a crash while writing it): that row is dropped
  bool v1 = false;         // the header is kGaitsCsvHeaderV1 (no stage column)
};

// Reads a gaits.csv, with or without the stage column. A missing or empty file gives no rows. Throws
// GaitsCsvError for a wrong header, a complete line that does not parse or an unknown stage; a last line
// without its newline is a torn tail, reported, not fatal.
GaitsCsv read_gaits_csv(const std::string& path);

struct MatchedResults {
  std::vector<const GaitResult*> done;  // by position in GaitList::gaits; nullptr: not in the file
  // Rows of gaits the list skips as repeats of another, matching that one: a file from before gaits were
  // made canonical (quick's A2 = 0 with p2 = pi, say). Left in the file, not used.
  size_t repeat_rows = 0;
};

// The first-stage results whose index and canonical parameters match the list's gaits (the optimiser's rows
// are left out: gait_optimiser.h replays them). Throws GaitsCsvError naming the first row that does not
// (another gait_search config made this file). Rows repeating an index with the same parameters keep the
// first.
MatchedResults match_results(const GaitsCsv& csv, const GaitList& list, const std::string& path);

// Writes `rows` with the gaits.csv header to `path` whole: to PATH.tmp, then renamed over PATH, so a reader
// (or a crash) never sees half a file. Used for pareto.csv. Throws std::runtime_error if it cannot.
void write_gaits_file(const std::string& path, const std::vector<const GaitResult*>& rows);

// The config's ranking as pareto.h's.
GaitRank gait_rank(GaitSearch::Rank r);

// Which rows a ranking takes: the first stage's (the search's own budget; what BC trains on and the summary's
// "best trig gait"), or every row, the optimiser's too (the summary's "best trig gait (equal budget)").
enum class GaitStages { kFirst, kAll };

// The `n` best gaits of a gaits.csv for a ranking (pareto.h: best_gaits), best first. Throws GaitsCsvError
// when the file cannot be read.
std::vector<GaitResult> best_gait_results(const std::string& path, GaitRank by, size_t n,
                                          GaitStages stages = GaitStages::kFirst);
// The same for rows already read (gait_rescore.h: a search's rows for another preference).
std::vector<GaitResult> best_gait_results(const GaitsCsv& csv, GaitRank by, size_t n,
                                          GaitStages stages = GaitStages::kFirst);

}  // namespace fishrl
