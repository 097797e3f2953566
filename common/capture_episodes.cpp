#include "capture_episodes.h"

#include <map>

namespace fishrl {

double CapturedEpisode::frame_return() const {
  double r = 0;
  for (auto& c : chunks)
    for (auto& f : c.frames()) r += f.reward();
  return r;
}

uint32_t CapturedEpisode::frames() const {
  uint32_t n = 0;
  for (auto& c : chunks) n += c.frames_size();
  return n;
}

CaptureStats read_captured_episodes(const std::string& path,
                                    const std::function<void(CapturedEpisode&&)>& on_episode,
                                    const std::set<uint64_t>* only) {
  auto wanted = [only](uint64_t episode_id) { return !only || only->count(episode_id) > 0; };
  CaptureStats st;
  CaptureReader reader(path);
  std::map<std::pair<uint64_t, uint32_t>, std::vector<wire::FrameChunk>> open;
  std::map<uint64_t, wire::EpisodeSpec> specs;
  capture::Record rec;
  while (reader.next(&rec)) {
    ++st.records;
    switch (rec.body_case()) {
      case capture::Record::kHeader:
        st.header = rec.header();
        break;
      case capture::Record::kChunk: {
        if (!wanted(rec.chunk().episode_id())) break;
        ++st.chunks;
        st.frames += rec.chunk().frames_size();
        auto key = std::make_pair(rec.chunk().episode_id(), rec.chunk().attempt());
        open[key].push_back(std::move(*rec.mutable_chunk()));
        break;
      }
      case capture::Record::kSpec:
        if (wanted(rec.spec().episode_id())) specs[rec.spec().episode_id()] = rec.spec();
        break;
      case capture::Record::kSummary: {
        const auto& s = rec.summary();
        if (!wanted(s.episode_id())) {
          ++st.skipped_episodes;
          break;
        }
        auto key = std::make_pair(s.episode_id(), s.attempt());
        CapturedEpisode ep;
        ep.summary = s;
        if (auto it = specs.find(s.episode_id()); it != specs.end()) {
          ep.spec = std::move(it->second);
          specs.erase(it);
        }
        if (auto it = open.find(key); it != open.end()) {
          ep.chunks = std::move(it->second);
          open.erase(it);
        }
        // Drop chunks of earlier, lost attempts of the same episode.
        for (auto it = open.begin(); it != open.end();)
          it = it->first.first == s.episode_id() ? (st.orphan_chunks += it->second.size(), open.erase(it))
                                                 : ++it;
        ++st.episodes;
        on_episode(std::move(ep));
        break;
      }
      case capture::Record::BODY_NOT_SET:
        break;
    }
  }
  for (auto& [k, v] : open) st.orphan_chunks += v.size();
  st.torn_tail_offset = reader.torn_tail_offset();
  st.corruptions = reader.corruptions();
  return st;
}

}  // namespace fishrl
