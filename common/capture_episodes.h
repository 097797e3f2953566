// Reassembles whole accepted episodes from a capture: the chunks of the attempt its summary names, in order.
#pragma once
#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "capture.h"

namespace fishrl {

struct CapturedEpisode {
  wire::EpisodeSpec spec;
  std::vector<wire::FrameChunk> chunks;
  wire::EpisodeSummary summary;
  // Sum of the frames' rewards (double accumulation of the float rewards on the wire).
  double frame_return() const;
  uint32_t frames() const;
};

struct CaptureStats {
  uint64_t records = 0, chunks = 0, frames = 0, episodes = 0;
  uint64_t orphan_chunks = 0;     // chunks of attempts that never completed (lost workers, or the torn end)
  uint64_t skipped_episodes = 0;  // accepted episodes left out by the `only` filter
  int64_t torn_tail_offset = -1;
  std::vector<CaptureProblem> corruptions;
  capture::Header header;
};

// Reads the whole capture, calling `on_episode` for each accepted episode in acceptance order.
// Throws std::runtime_error if the file is not a capture file; corruption and torn tails go into the stats.
// `only` (optional): deliver just these episode ids; the chunks of others are not kept (a gait search's
// capture is large and BC wants a few of its episodes), and chunks/frames/episodes count the kept ones.
CaptureStats read_captured_episodes(const std::string& path,
                                    const std::function<void(CapturedEpisode&&)>& on_episode,
                                    const std::set<uint64_t>* only = nullptr);

}  // namespace fishrl
