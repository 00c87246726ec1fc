// Which tracks the module reports (seed 001, section III.2, tracks handed
// to the decision layer). A confirmed track updated this frame is always
// reported. A coasting one (no detection this frame, predicted by its
// Kalman filter) only while there is still reason to believe it:
//  - at least coast_min_changed_fraction of its predicted box is changed in
//    this frame's background-subtracted image B (something there still
//    moves against the background); a frame without a B (warm-up, failed
//    fit: changed_fraction < 0) does not hide it;
//  - its centre standard deviation (TrackReport::centre_std_px, growing
//    with each missed frame) is at most coast_max_centre_std_rel of its
//    size sqrt(w h).
// The track itself stays alive with its id for the tracker's
// max_coast_s either way, so a target that comes back keeps it. On
// vtest_a the two rules take recall / precision 0.860 / 0.829 to
// 0.844 / 0.880 (docs/moving-obstacles.md). Pure.
#pragma once
#include "algo/tracking/multi_target_tracker.hpp"

namespace loom {

struct TrackReportingConfig {
  double coast_min_changed_fraction = 0.1;  // 0: every coasting track is reported
  double coast_max_centre_std_rel = 0.3;
};

// `changed_fraction`: MotionDetector::changed_fraction(track.box()), or < 0 when unknown.
bool report_track(const TrackReport& track, double changed_fraction, const TrackReportingConfig& config);

}  // namespace loom
