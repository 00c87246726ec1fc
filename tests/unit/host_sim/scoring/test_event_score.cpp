// The event score of ../shared/tools/score_events.py, re-implemented for the
// benchmark; tests/integration checks both agree on real runs.
#include <doctest/doctest.h>

#include "host_sim/scoring/event_score.hpp"

using loom::host::score_events;

TEST_CASE("an event is found by a flag within its lead window; flags elsewhere are false alarms") {
  //                          0  1  2  3  4  5  6  7  8  9 10 11 12 13
  const std::vector<int> labels{0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 0, 0, 0};
  std::vector<int> flags(labels.size(), 0);
  flags[4] = 1;  // 4 frames before the event: inside a lead of 5
  auto s = score_events(labels, flags, 5);
  CHECK(s.events == 1);
  CHECK(s.detected == 1);
  CHECK(s.false_alarms == 0);
  REQUIRE(s.first_flag_offsets.size() == 1);
  CHECK(s.first_flag_offsets[0] == -4);
  CHECK(s.negative_frames == 14 - 8);
  flags[1] = 1;   // outside the window
  flags[12] = 1;  // after the event
  s = score_events(labels, flags, 5);
  CHECK(s.false_alarms == 2);
}

TEST_CASE("two events and no flags: nothing detected, no false alarm") {
  const std::vector<int> labels{1, 1, 0, 0, 0, 0, 0, 0, 0, 1};
  const auto s = score_events(labels, std::vector<int>(labels.size(), 0));
  CHECK(s.events == 2);
  CHECK(s.detected == 0);
  CHECK(s.false_alarms == 0);
}
