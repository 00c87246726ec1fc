// The rules of the frontal validation set's score (host_sim/scoring/
// frontal_score, docs/frontal-validation.md) on hand-made detections.csv and
// truth.csv: the first flag's true TTC decides in window / early / late;
// a flag is a rise of the obstacle column; figures and the worst seed.
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "host_sim/scoring/frontal_score.hpp"
#include "tests/support/temp_folder.hpp"

namespace {

using namespace loom::host;

// truth.csv of frames 1..n at 10 Hz, closing at 1 m/s from TTC start_s (frames 4-5 dropped).
std::string truth_csv(int n, double start_s) {
  std::string text = std::string(kFrontalTruthCsvHeader) + "\n";
  for (int f = 1; f <= n; ++f) {
    if (f == 4 || f == 5) continue;
    FrontalTruth t;
    t.frame = f;
    t.t_s = 0.1 * (f - 1);
    t.in_path = true;
    t.ttc_s = start_s - t.t_s;
    t.distance_m = t.ttc_s;
    t.object = 0;
    text += frontal_truth_row(t) + "\n";
  }
  return text;
}

// detections.csv with extra columns around the two that are read.
std::string detections_csv(int n, const std::vector<int>& flagged) {
  std::string text = "frame,t_s,keypoints,obstacle,hover,dropped_frames\n";
  for (int f = 1; f <= n; ++f) {
    if (f == 4 || f == 5) continue;
    int flag = 0;
    for (int g : flagged) flag |= g == f ? 1 : 0;
    text += std::to_string(f) + ",0.0, 12," + std::to_string(flag) + ",0,0\n";
  }
  return text;
}

ClipScore score_files(FrontalClipKind kind, const std::string& truth, const std::string& detections) {
  loom::test::TempFolder tmp;
  REQUIRE(tmp.write("truth.csv", truth));
  REQUIRE(tmp.write("detections.csv", detections));
  std::vector<FrontalTruthRow> t;
  std::vector<FlagRow> f;
  std::string error;
  REQUIRE_MESSAGE(read_frontal_truth(tmp.file("truth.csv"), &t, &error), error);
  REQUIRE_MESSAGE(read_detection_flags(tmp.file("detections.csv"), &f, &error), error);
  ClipScore score;
  REQUIRE_MESSAGE(score_frontal_clip(kind, t, f, TtcWindow{}, &score, &error), error);
  return score;
}

}  // namespace

TEST_CASE("an approach's first flag: early above 2 s, in window from 2 s to 0.5 s, late below, or never") {
  // 40 frames at 10 Hz from TTC 4 s: frame f has TTC 4 - 0.1 (f - 1).
  const std::string truth = truth_csv(40, 4.0);
  ClipScore s = score_files(FrontalClipKind::kApproach, truth, detections_csv(40, {25, 26, 30}));
  CHECK(s.outcome == ApproachOutcome::kInWindow);  // TTC 1.6 s
  CHECK(s.first_flag_frame == 25);
  CHECK(s.first_flag_ttc_s == doctest::Approx(1.6));
  CHECK(s.flag_onsets == 2);
  CHECK(s.flagged_frames == 3);
  CHECK(s.frames == 38);
  CHECK(score_files(FrontalClipKind::kApproach, truth, detections_csv(40, {10, 25})).outcome ==
        ApproachOutcome::kEarly);  // TTC 3.1 s
  CHECK(score_files(FrontalClipKind::kApproach, truth, detections_csv(40, {21})).outcome ==
        ApproachOutcome::kInWindow);  // exactly 2.0 s
  CHECK(score_files(FrontalClipKind::kApproach, truth, detections_csv(40, {36})).outcome ==
        ApproachOutcome::kInWindow);  // exactly 0.5 s
  CHECK(score_files(FrontalClipKind::kApproach, truth, detections_csv(40, {37, 38})).outcome ==
        ApproachOutcome::kLate);  // 0.4 s
  CHECK(score_files(FrontalClipKind::kApproach, truth, detections_csv(40, {})).outcome ==
        ApproachOutcome::kNeverFlagged);
}

TEST_CASE("a flag on a frame without truth is an error; a missing column names itself") {
  loom::test::TempFolder tmp;
  REQUIRE(tmp.write("d.csv", "frame,obstacle\n4,1\n"));
  REQUIRE(tmp.write("bad.csv", "frame,flag\n1,0\n"));
  std::vector<FlagRow> flags;
  std::string error;
  CHECK_FALSE(read_detection_flags(tmp.file("bad.csv"), &flags, &error));
  CHECK(error.find("'obstacle'") != std::string::npos);
  REQUIRE(read_detection_flags(tmp.file("d.csv"), &flags, &error));
  std::vector<FrontalTruthRow> truth{{1, true, 3.0}};
  ClipScore score;
  CHECK_FALSE(score_frontal_clip(FrontalClipKind::kApproach, truth, flags, TtcWindow{}, &score, &error));
}

TEST_CASE("figures per seed, their mean and the worst seed; the scripts' line") {
  ClipScore in_window, early, passing, nonapproach;
  in_window.outcome = ApproachOutcome::kInWindow, in_window.first_flag_frame = 3, in_window.first_flag_ttc_s = 1.0;
  early.outcome = ApproachOutcome::kEarly, early.first_flag_frame = 1, early.first_flag_ttc_s = 3.0;
  passing.kind = FrontalClipKind::kPassing, passing.frames = 500, passing.flag_onsets = 1;
  nonapproach.kind = FrontalClipKind::kNonApproach, nonapproach.frames = 1000, nonapproach.flag_onsets = 0;
  const FrontalFigures a = frontal_figures({in_window, early, passing, nonapproach});
  CHECK(a.approaches == 2);
  CHECK(a.in_window_fraction() == doctest::Approx(0.5));
  CHECK(a.early_fraction() == doctest::Approx(0.5));
  CHECK(a.missed_fraction() == doctest::Approx(0.0));
  CHECK(a.median_first_flag_ttc_s == doctest::Approx(3.0));  // nearest rank: the upper middle
  CHECK(a.passing_flags_per_1000() == doctest::Approx(2.0));
  CHECK(a.nonapproach_flags_per_1000() == doctest::Approx(0.0));
  const FrontalFigures b = frontal_figures({in_window, in_window, passing, passing});
  const FrontalSeedSummary s = summarise_seeds({a, b}, {1, 2});
  CHECK(s.seeds == 2);
  CHECK(s.approaches == 4);
  CHECK(s.in_window == doctest::Approx(0.75));
  CHECK(s.worst_in_window == doctest::Approx(0.5));
  CHECK(s.worst_in_window_seed == 1);
  CHECK(s.worst_passing_per_1000 == doctest::Approx(2.0));
  const std::string line = frontal_eval_line(s);
  CHECK(line.rfind("frontal_eval seeds=2 approaches=4 in_window=0.7500 early=0.2500 missed=0.0000 ", 0) == 0);
  CHECK(line.find(" worst_in_window=0.5000 worst_passing_flags_per_1000=2.000") != std::string::npos);
}
