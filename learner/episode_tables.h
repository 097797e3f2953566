// The run directory's two tables of accepted episodes: arrivals.csv, the service's log (one row as each
// episode is accepted: worker, attempt, wall time), and episodes.csv, the run's result (one row per episode
// in episode-id order, with nothing that depends on which worker ran it or when), so that the same build,
// config and seed write the same episodes.csv whatever the number of workers and their timing.
#pragma once
#include <cstdint>
#include <fstream>
#include <map>
#include <string>

#include "lease_table.h"

namespace fishrl {

class EpisodeTables {
 public:
  // Opens (appends to) RUN/arrivals.csv and RUN/episodes.csv, writing their headers when new.
  explicit EpisodeTables(const std::string& run_dir);

  // An accepted episode: its arrivals.csv row now, its episodes.csv row once every lower id is resolved.
  void accept(const CompletedEpisode& ep);
  // Writes the held rows of ids below `first_unresolved` (LeaseTable::first_unresolved_episode): every
  // episode before them was accepted (its row is written) or abandoned (it has none).
  void release_before(uint64_t first_unresolved);
  // At shutdown: every held row, in id order (their frames are in the capture either way).
  void release_all();
  size_t held() const { return held_.size(); }

  static const char* arrivals_header();
  static const char* episodes_header();

 private:
  std::ofstream arrivals_, episodes_;
  std::map<uint64_t, std::string> held_;  // episodes.csv rows by episode id
};

}  // namespace fishrl
