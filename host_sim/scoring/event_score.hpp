// Event recall and false alarms of per-frame obstacle flags against 0/1
// labels: the rule of ../shared/tools/score_events.py, in C++ so that the
// benchmark and the tests can score without Python (an integration test
// checks both agree). An event is a maximal run of 1s; it is detected when
// a flag falls in [first - lead, last]; a flag outside every such window
// is a false alarm. Positions are sequence positions, not frame numbers.
#pragma once
#include <vector>

namespace loom::host {

struct EventScore {
  int events = 0;
  int detected = 0;
  int false_alarms = 0;
  int negative_frames = 0;
  std::vector<int> first_flag_offsets;  // per detected event; < 0: before its first 1
};

EventScore score_events(const std::vector<int>& labels, const std::vector<int>& flags, int lead_frames = 5);

}  // namespace loom::host
