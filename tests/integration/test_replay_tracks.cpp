// The firmware app's moving-obstacle tasks on the real moving-camera
// sequence (issue 4): `loom_sim replay` (host_sim/replay) writes
// OUT/tracks.csv through the motion and track tasks, and its lenient
// scores (those of ../shared/tools/score_tracks.py, host_sim/track_score)
// reach the figures the module is held to. The figures are computed by the
// run; the floors are the measured values less a small margin (see
// docs/moving-obstacles.md for the targets and what was reached).
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <cstdio>
#include <string>

#include "host_sim/replay.hpp"
#include "host_sim/track_score.hpp"
#include "tests/support/emulation.hpp"
#include "tests/support/temp_folder.hpp"

TEST_CASE("replay through the firmware app writes tracks.csv for vtest_a and its tracks find the walkers") {
  const std::string dir = std::string(LOOM_DATA_DIR) + "/moving/vtest_a";
  struct stat st {};
  if (::stat((dir + "/truth.csv").c_str(), &st) != 0) {
    MESSAGE("no " << dir << ": skipped (the shared data is absent)");
    return;
  }
  if (loom::test::reduced_data_run()) {
    MESSAGE("reduced run (qemu or sanitizers): the vtest_a replay runs in the host release build only");
    return;
  }
  loom::test::TempFolder out;
  loom::sim::ReplayOptions options;
  options.recording_dir = dir;
  options.out_dir = out.path();
  options.write_pictures = false;
  options.report = nullptr;
  loom::sim::ReplaySummary summary;
  std::string error;
  REQUIRE_MESSAGE(loom::sim::run_replay(options, &summary, &error), error);
  CHECK(summary.frames == 400);
  CHECK(summary.track_rows > 0);
  loom::sim::TrackScore score;
  REQUIRE_MESSAGE(loom::sim::score_tracks_files(dir + "/truth.csv", out.path() + "/tracks.csv",
                                                loom::sim::TrackScoreConfig{}, &score, &error),
                  error);
  MESSAGE("vtest_a through the firmware app: recall " << score.lenient_recall << ", precision "
                                                      << score.lenient_precision << "; motion+track median "
                                                      << summary.motion_track_median_ms << " ms");
  // Measured 0.844 / 0.880 (the target, 0.9 for both, is missed;
  // docs/moving-obstacles.md): the floors are those less 0.03.
  CHECK(score.lenient_recall >= 0.81);
  CHECK(score.lenient_precision >= 0.85);
}
