#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>

#include "capture_episodes.h"
#include "replay.h"

namespace fishrl::replay {

int export_csv(const std::string& path, const std::string& out_path) {
  std::vector<CapturedEpisode> eps;
  CaptureStats st = read_captured_episodes(path, [&](CapturedEpisode&& e) { eps.push_back(std::move(e)); });
  // Columns are fixed by the first frame's sizes and the union of map keys, so every row lines up.
  size_t nobs = 0, nact = 0;
  std::set<std::string> terms, info;
  for (auto& e : eps)
    for (auto& c : e.chunks)
      for (auto& f : c.frames()) {
        nobs = std::max<size_t>(nobs, f.obs_size());
        nact = std::max<size_t>(nact, f.action_size());
        for (auto& [k, v] : f.reward_terms()) terms.insert(k);
        for (auto& [k, v] : f.info()) info.insert(k);
      }
  std::ofstream file;
  if (out_path != "-") {
    file.open(out_path);
    if (!file) throw std::runtime_error("cannot write " + out_path);
  }
  std::ostream& out = out_path == "-" ? std::cout : file;
  out.precision(9);
  out << "episode_id,attempt,tag,step";
  for (size_t i = 0; i < nobs; ++i) out << ",obs_" << i;
  for (size_t i = 0; i < nact; ++i) out << ",action_" << i;
  out << ",reward,terminated,truncated,log_prob,value,weights_version";
  for (auto& k : terms) out << ",r_" << k;
  for (auto& k : info) out << "," << k;
  out << '\n';
  for (auto& e : eps)
    for (auto& c : e.chunks)
      for (auto& f : c.frames()) {
        out << c.episode_id() << ',' << c.attempt() << ',' << e.spec.tag() << ',' << f.step();
        for (size_t i = 0; i < nobs; ++i) out << ',' << (i < size_t(f.obs_size()) ? f.obs(i) : 0.f);
        for (size_t i = 0; i < nact; ++i) out << ',' << (i < size_t(f.action_size()) ? f.action(i) : 0.f);
        out << ',' << f.reward() << ',' << int(f.terminated()) << ',' << int(f.truncated()) << ','
            << f.log_prob() << ',' << f.value() << ',' << f.weights_version();
        for (auto& k : terms) {
          auto it = f.reward_terms().find(k);
          out << ',' << (it == f.reward_terms().end() ? 0.f : it->second);
        }
        for (auto& k : info) {
          auto it = f.info().find(k);
          out << ',';
          if (it != f.info().end()) out << it->second;
        }
        out << '\n';
      }
  std::fprintf(stderr, "wrote %zu episodes (%llu frames)%s\n", eps.size(), (unsigned long long)st.frames,
               st.torn_tail_offset >= 0 ? "; torn tail skipped" : "");
  return st.corruptions.empty() ? 0 : 1;
}

}  // namespace fishrl::replay
