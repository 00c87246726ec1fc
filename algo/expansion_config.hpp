// Every parameter of the size-expansion detector (seed 000, Algorithm 1,
// Eq. 1-9) in one place, with its default and where it comes from.
// ExpansionConfig{} is the project's default mode; ExpansionConfig::paper()
// is the literal method (consecutive frames, both described each step,
// ratio 0.28, no consensus, no hysteresis).
#pragma once

#include "algo/descriptor_matcher.hpp"
#include "algo/feature_frontend.hpp"
#include "algo/similarity_fit.hpp"

namespace loom {

struct ExpansionConfig {
  // --- Camera and ROI (section 3.1, Fig. 4) ---
  double camera_fov_diag_deg = 92.0;  // the paper's AR.Drone front camera
  double roi_fov_diag_deg = 62.0;

  // --- Keypoints (section 3.1) ---
  FeatureConfig features{};

  // --- Matching (Algorithm 2, Eq. 1) ---
  // Lowe's ratio. The paper's 0.28 keeps almost nothing on real frames
  // (anchors.md: 0 of 6 events); with the consensus below a loose ratio
  // gives the geometry enough matches to choose from.
  float match_ratio = 0.8f;
  bool mutual_check = true;
  // Gate radius as a fraction of the ROI diagonal (0: none, the paper).
  float match_gate_fraction = 0.3f;

  // --- The interval between the compared frames (anchors.md) ---
  // The Eq. 7 thresholds mean a time to contact only for a given interval:
  // ratio(C) >= 1.7 is TTC <= 3.3 intervals. The reference frame is the one
  // `interval_frames` before the current one, or, when interval_s > 0, the
  // newest one at least interval_s older (bounded by the feature history).
  int interval_frames = 2;
  double interval_s = 0.0;

  // --- Growth (Eq. 2) ---
  // Keep a match when size_cur > size_ref * (1 + growth_margin); 0 is the paper.
  float growth_margin = 0.0f;

  // --- State (Eq. 7) and hover (Algorithm 3) ---
  double size_ratio_threshold = 1.2;   // ratio(mkp), Eq. 5
  double area_ratio_threshold = 1.7;   // ratio(C), Eq. 6
  double hover_size_ratio = 1.5;
  double hover_area_ratio = 2.0;
  // When > 0 the thresholds follow the actual interval dt of each pair:
  // area = (1 + dt / ttc_threshold_s)^2, and the size threshold keeps the
  // paper's proportion (1.2 - 1) / (sqrt(1.7) - 1) of the linear scale.
  double ttc_threshold_s = 0.0;

  // --- Departures from the paper for real frames (each can be switched off) ---
  bool expansion_consensus = true;        // one expansion centre (similarity_fit.hpp)
  float consensus_tolerance_fraction = 0.015f;  // inlier radius / ROI diagonal
  int consensus_iterations = 200;
  // Up to this many consensus sets are peeled off one after another (the
  // background, the obstacle, a second obstacle); the most expanding one
  // that passes the tests below is the obstacle.
  int consensus_models = 3;
  // "About to hit": the centre of expansion (where the camera is heading)
  // lies on the obstacle. A wall slipping past expands too, but about a
  // centre outside itself. Margin: a fraction of the obstacle box's size.
  bool require_centre_on_obstacle = true;
  float centre_margin_fraction = 0.15f;
  int min_kept_points = 8;                // fewer kept matches: no decision
  double min_hull_fraction = 0.01;        // current hull area / ROI area
  // Hysteresis: the obstacle flag needs the state in confirm_min_frames of
  // the last confirm_window_frames evaluations (1 of 1 is the paper).
  int confirm_window_frames = 3;
  int confirm_min_frames = 2;

  // The paper's literal behaviour.
  static ExpansionConfig paper();
};

}  // namespace loom
