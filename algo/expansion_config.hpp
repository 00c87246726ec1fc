// Every parameter of the size-expansion detector (seed 000, Algorithm 1,
// Eq. 1-9) in one place, with its default and where it comes from.
// ExpansionConfig{} is the project's default mode; ExpansionConfig::paper()
// is the literal method (consecutive frames, both described each step,
// OpenCV's SIFT defaults, ratio 0.28, Eq. 7 with 1.2 / 1.7, no consensus,
// no hysteresis).
//
// The defaults were chosen on the six real development sequences
// (../shared/data: Himax nano-drone and DroNet Zurich bicycle frames,
// replayed at 30 Hz because no rate is published) and each sits inside a
// plateau of settings that score the same, not on a knife edge; the
// reasons are physical and are given next to each value.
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
  float match_gate_fraction = 0.25f;

  // --- The interval between the compared frames (anchors.md) ---
  // The Eq. 7 thresholds mean a time to contact only for a given interval:
  // ratio(C) >= 1.7 is TTC <= 3.3 intervals. The reference frame is the one
  // `interval_frames` before the current one, or, when interval_s > 0, the
  // newest one at least interval_s older (bounded by the feature history).
  int interval_frames = 1;
  double interval_s = 0.0;
  // Departure (interval ladder): the current frame is compared with the
  // frames interval_frames, 2x, 4x ... up to max_interval_frames before it
  // (each described once, kept in the ring) and the most telling pair
  // decides. A fast flight is measured over one frame before the obstacle
  // leaves the view; a slow approach (a walker towards a bicycle camera,
  // 2-4 % a frame) only rises above the matching noise over several frames.
  // The same TTC thresholds apply to every rung, so nothing is tuned per
  // speed. max_interval_frames <= interval_frames: one interval (the paper).
  int max_interval_frames = 8;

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
  // Default 0.25 s (7.5 frames at 30 Hz): "closing" on what fills the view.
  // Forward flight makes the whole view expand all the time (a corridor
  // flown fast reaches TTC ~ 8-10 frames on its walls), so only a short
  // time to contact is an alarm; every setting from 5 to 9 frames scores
  // the same on the development data.
  double ttc_threshold_s = 0.2;
  // Departure ("looming"): a consensus set that expands faster than the
  // rest of the view (the largest other set, taken as not contracting) is
  // an object nearer than its background and approaching; it is flagged
  // when its time to contact relative to the background is at most
  // relative_ttc_threshold_s and its relative linear expansion over the
  // pair is at least min_relative_expansion (below 20 % two nearby sets
  // of ten points differ by chance: the matching noise). This catches an
  // obstacle moving towards a slow or still camera (DroNet's walker) which
  // the closing test cannot see without firing on every forward flight.
  // Scores are flat for 1.0-2.7 s and for 0.2-0.25; <= 0 turns it off.
  double relative_ttc_threshold_s = 2.0;
  double min_relative_expansion = 0.2;

  // --- Departures from the paper for real frames (each can be switched off) ---
  bool expansion_consensus = true;        // one expansion centre (similarity_fit.hpp)
  float consensus_tolerance_fraction = 0.015f;  // inlier radius / ROI diagonal
  int consensus_iterations = 200;
  // Up to this many consensus sets are peeled off one after another (the
  // background, the obstacle, a second obstacle, the ground); each is tested.
  int consensus_models = 4;
  // A set's area expansion is tested both as its hull ratio (Eq. 6) and as
  // its similarity's scale squared, the smaller must pass (and the larger
  // of the background's is divided out): the hull of ten points is decided
  // by its extreme points, the least-squares scale by all of them.
  bool require_model_agreement = true;
  // "About to hit": the centre of expansion lies on the obstacle. Off by
  // default: on real flights the camera rotates and approaches at an angle,
  // which moves the fixed point of the similarity by rotation / (s - 1),
  // often outside the ROI (the glass wall of himax/test_10, the car of
  // test_23, the walker of DSCN2571 are all approached so). The ROI itself
  // (62 of 92 deg) is the paper's "in the path" test.
  bool require_centre_on_obstacle = false;
  float centre_margin_fraction = 0.15f;
  // A consensus set needs this many kept points to be measured: ten
  // points spread over the obstacle fix its scale to a few percent; sets
  // of 6-8 points occur by chance among a few hundred loose matches.
  int min_kept_points = 9;
  double min_hull_fraction = 0.01;        // current hull area / ROI area
  // Hysteresis: the obstacle flag needs the state in confirm_min_frames of
  // the last confirm_window_frames evaluations (1 of 1 is the paper), and
  // once raised it is held for release_frames frames without the state
  // (an obstacle seen closing does not go away when it fills the view and
  // its texture is lost; 0 is the paper).
  int confirm_window_frames = 3;
  int confirm_min_frames = 2;
  int release_frames = 3;

  // The paper's literal behaviour.
  static ExpansionConfig paper();
};

}  // namespace loom
