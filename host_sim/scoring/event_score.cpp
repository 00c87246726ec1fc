#include "host_sim/scoring/event_score.hpp"

#include <algorithm>

namespace loom::host {

EventScore score_events(const std::vector<int>& labels, const std::vector<int>& flags, int lead_frames) {
  EventScore s;
  const int n = static_cast<int>(labels.size());
  std::vector<char> window(labels.size(), 0);
  for (int i = 0; i < n;) {
    if (!labels[std::size_t(i)]) {
      ++i;
      continue;
    }
    int j = i;
    while (j + 1 < n && labels[std::size_t(j + 1)]) ++j;
    ++s.events;
    const int from = std::max(0, i - lead_frames);
    int first = -1;
    for (int k = from; k <= j; ++k) {
      window[std::size_t(k)] = 1;
      if (first < 0 && k < static_cast<int>(flags.size()) && flags[std::size_t(k)]) first = k;
    }
    if (first >= 0) {
      ++s.detected;
      s.first_flag_offsets.push_back(first - i);
    }
    i = j + 1;
  }
  for (int k = 0; k < n; ++k) {
    if (window[std::size_t(k)]) continue;
    ++s.negative_frames;
    if (k < static_cast<int>(flags.size()) && flags[std::size_t(k)]) ++s.false_alarms;
  }
  return s;
}

}  // namespace loom::host
