#include "episode_tables.h"

#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace fishrl {
namespace {

// The episode's physics (empty for environments without it): the training curves' C_T and eta.
void physics_columns(std::ostream& o, const wire::EpisodeSummary& s) {
  for (const char* k : {"ct", "cl", "cp", "eta", "st"}) {
    o << ',';
    if (auto it = s.metrics().find(k); it != s.metrics().end()) o << it->second;
  }
}

// The return is recomputed from the accepted frames, so a replay checks data, not a copied number.
double frames_return(const CompletedEpisode& ep) {
  double ret = 0;
  for (auto& c : ep.chunks)
    for (auto& f : c.frames()) ret += f.reward();
  return ret;
}

std::ofstream open_table(const std::string& path, const char* header) {
  const bool is_new = !std::ifstream(path).good();
  std::ofstream f(path, std::ios::app);
  if (!f) throw std::runtime_error("cannot open " + path + " for appending");
  f << std::setprecision(10);
  if (is_new) f << header << '\n' << std::flush;
  return f;
}

}  // namespace

const char* EpisodeTables::arrivals_header() {
  return "episode_id,attempt,worker,tag,steps,return,reported_return,terminated,truncated,early_stop,wall_s,"
         "ct,"
         "cl,cp,eta,st";
}
const char* EpisodeTables::episodes_header() {
  return "episode_id,tag,steps,return,reported_return,terminated,truncated,early_stop,ct,cl,cp,eta,st";
}

EpisodeTables::EpisodeTables(const std::string& run_dir)
    : arrivals_(open_table(run_dir + "/arrivals.csv", arrivals_header())),
      episodes_(open_table(run_dir + "/episodes.csv", episodes_header())) {}

void EpisodeTables::accept(const CompletedEpisode& ep) {
  const auto& s = ep.summary;
  const double ret = frames_return(ep);
  arrivals_ << s.episode_id() << ',' << s.attempt() << ',' << ep.worker << ',' << ep.spec.tag() << ','
            << s.steps() << ',' << ret << ',' << s.episode_return() << ',' << int(s.terminated()) << ','
            << int(s.truncated()) << ',' << s.early_stop() << ',' << s.wall_s();
  physics_columns(arrivals_, s);
  arrivals_ << '\n' << std::flush;
  std::ostringstream row;
  row << std::setprecision(10) << s.episode_id() << ',' << ep.spec.tag() << ',' << s.steps() << ',' << ret
      << ',' << s.episode_return() << ',' << int(s.terminated()) << ',' << int(s.truncated()) << ','
      << s.early_stop();
  physics_columns(row, s);
  held_[s.episode_id()] = row.str();
}

void EpisodeTables::release_before(uint64_t first_unresolved) {
  auto it = held_.begin();
  for (; it != held_.end() && it->first < first_unresolved; ++it) episodes_ << it->second << '\n';
  if (it == held_.begin()) return;
  held_.erase(held_.begin(), it);
  episodes_.flush();
}

void EpisodeTables::release_all() {
  for (auto& [id, row] : held_) episodes_ << row << '\n';
  held_.clear();
  episodes_.flush();
}

}  // namespace fishrl
