#include <cstdio>

#include "capture_episodes.h"
#include "replay.h"

namespace fishrl::replay {

int verify(const std::string& path) {
  CaptureStats st = read_captured_episodes(path, [](CapturedEpisode&&) {});
  std::printf(
      "capture %s\n  run: %s\n  records: %llu\n  chunks: %llu\n  frames: %llu\n  episodes: %llu\n"
      "  chunks of lost attempts: %llu\n",
      path.c_str(), st.header.run_name().c_str(), (unsigned long long)st.records,
      (unsigned long long)st.chunks, (unsigned long long)st.frames, (unsigned long long)st.episodes,
      (unsigned long long)st.orphan_chunks);
  if (st.torn_tail_offset >= 0)
    std::printf("  torn tail at byte %lld: the last record was cut short (a crash while writing); skipped\n",
                (long long)st.torn_tail_offset);
  for (auto& c : st.corruptions)
    std::printf("  CORRUPT at byte %llu: %s\n", (unsigned long long)c.offset, c.what.c_str());
  std::printf("%s\n", st.corruptions.empty() ? "OK" : "CORRUPT");
  return st.corruptions.empty() ? 0 : 1;
}

}  // namespace fishrl::replay
