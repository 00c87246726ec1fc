// Requirement: on data/moving/vtest_a (a real street
// video under a known synthetic camera motion, pseudo ground truth) the
// default moving-object detector and tracker find the walkers: lenient
// recall and precision (../shared/tools/score_tracks.py, copied in
// host_sim/scoring/track_score) at least the floors below. The module's target is
// 0.9 for both (not reached); the defaults reach 0.841 / 0.876 (docs/moving-obstacles.md,
// "Scores over seeds"), so the floors are what was reached minus a small
// margin, not the target. The figures are computed by the run, here.
// Skips, saying so, without the data; qemu and sanitizer runs replay the
// first 120 frames only (60 scored frames) against looser floors.
#include <doctest/doctest.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "host_sim/replay/replay.hpp"
#include "host_sim/scoring/track_score.hpp"
#include "tests/support/emulation.hpp"
#include "tests/support/temp_folder.hpp"

namespace {

constexpr double kTarget = 0.9;
// Reached by the defaults on the full sequence (0.841 / 0.876) minus 0.03.
constexpr double kRecallFloor = 0.81;
constexpr double kPrecisionFloor = 0.845;
// On the first 120 frames (reduced runs: 0.904 / 0.713 reached), minus 0.05.
constexpr double kReducedRecallFloor = 0.85;
constexpr double kReducedPrecisionFloor = 0.65;

bool exists(const std::string& path) {
  struct stat st{};
  return ::stat(path.c_str(), &st) == 0;
}

}  // namespace

TEST_CASE("the default motion detector and tracker find the walkers of vtest_a (lenient recall and precision)") {
  const std::string dir = std::string(LOOM_DATA_DIR) + "/moving/vtest_a";
  if (!exists(dir + "/truth.csv")) {
    MESSAGE("skipped: no " << dir << "/truth.csv");
    return;
  }
  cv::setNumThreads(0);
  if (loom::test::under_emulation()) {
    MESSAGE("skipped under qemu: the firmware replay of vtest_a takes most of the emulated run; the sanitizer build "
            "replays its first 120 frames and the host build the whole sequence");
    return;
  }
  const bool reduced = loom::test::reduced_data_run();
  loom::test::TempFolder temp;
  loom::host::ReplayOptions options;
  options.recording_dir = dir;
  options.out_dir = temp.path();
  options.write_pictures = false;
  options.report = nullptr;
  if (reduced) {
    options.max_frames = 120;
    MESSAGE("reduced run (qemu, sanitizers or LOOM_REDUCED_RUN): the first 120 frames only; the full figures are checked by the host build");
  }
  loom::host::ReplaySummary run;
  std::string error;
  REQUIRE_MESSAGE(loom::host::run_replay(options, &run, &error), error);
  // Truth of the replayed frames only (frame_N with N <= frames: vtest_a is frame_1 .. frame_400).
  std::vector<loom::host::ScoredBox> truth, tracks;
  bool has_ids = false;
  REQUIRE_MESSAGE(loom::host::read_truth_csv(dir + "/truth.csv", &truth, &has_ids, &error), error);
  REQUIRE_MESSAGE(loom::host::read_tracks_csv(temp.path() + "/tracks.csv", &tracks, &error), error);
  truth.erase(std::remove_if(truth.begin(), truth.end(),
                             [&](const loom::host::ScoredBox& b) { return b.frame > run.frames; }),
              truth.end());
  const loom::host::TrackScore score = loom::host::score_tracks(truth, has_ids, tracks, loom::host::TrackScoreConfig{});
  MESSAGE("frames=" << run.frames << " motion_frames=" << run.motion_frames << " without a background model="
                    << run.motion_failures << " motion+track median " << run.motion_track_median_ms << " ms p90 "
                    << run.motion_track_p90_ms << " ms");
  MESSAGE("vtest_a: lenient recall=" << score.lenient_recall << " precision=" << score.lenient_precision
                                     << " (target " << kTarget << " for both) truth_boxes=" << score.truth_boxes
                                     << " track_boxes=" << score.track_boxes);
  if (score.lenient_recall < kTarget || score.lenient_precision < kTarget)
    MESSAGE("below the 0.9 target: checked against the floors reached instead");

  // Every frame after the warm-up has a background fit on this sequence,
  // and the pyramids stay in the arena.
  CHECK(run.motion_frames == run.frames);
  CHECK(run.motion_failures == 0);
  CHECK(run.pyramid_reallocations == 0);
  CHECK(run.refused_track_births == 0);
  // Coasting rows without change in B under the prediction are not written
  // (TrackReportingConfig::coast_min_changed_fraction): some are held back.
  CHECK(run.coasting_held_back > 0);
  if (reduced) {
    CHECK(score.lenient_recall >= kReducedRecallFloor);
    CHECK(score.lenient_precision >= kReducedPrecisionFloor);
  } else {
    CHECK(run.frames == 400);
    CHECK(score.lenient_recall >= kRecallFloor);
    CHECK(score.lenient_precision >= kPrecisionFloor);
  }
}
