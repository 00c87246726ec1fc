// Multi-target tracking of the moving-object boxes: seed 001, section III.2
// ("In L previous frames, particular detected object is identif[ied] ... and
// check[ed] for consisten[cy]. By using kalman output, correct the
// miss-detection in current frame"), one BoxKalman (algo/tracking/box_kalman.hpp)
// per track, fed by the per-frame boxes of section III.1.
//
// Where it departs from the seed, and why (the seed names no method for any
// of these steps):
// - association is global nearest neighbour: the squared Mahalanobis
//   distance d2 = y^T S^-1 y of every track-detection pair, gated at the
//   chi-square quantile for 4 dof (gate_chi2), then one optimal assignment
//   (Hungarian, shortest augmenting paths, O(n^3) on at most
//   kMaxAssignmentSize = 32 rows and columns, a few tens of microseconds).
//   Leaving a track or a detection unassigned costs gate_chi2 / 2, so a pair
//   is worth d2 - gate_chi2 < 0 and the assignment minimises the sum of those
//   over the pairs it makes. Optimal rather than greedy because greedy
//   best-first lets one early cheap pair steal the detection two crossing
//   targets both need; at this size the optimum costs nothing.
// - a fallback gate: a pair outside the Mahalanobis gate is still feasible
//   when the boxes overlap (IoU >= fallback_min_iou) or the detection's
//   centre lies within fallback_centre_radius_rel * sqrt(w h) of the
//   predicted centre. The boxes are cluster extents, and a cluster that
//   splits or merges changes the box size in one frame far more than the
//   Gaussian size noise allows, while the object is plainly the same. A
//   fallback pair weighs -gate_chi2 * score / 2 (score = the larger of the
//   IoU and 1 - distance / radius), never more than a Mahalanobis pair at
//   half the gate, so a real gated match wins over it.
// - lifecycle: a detection no track takes starts a tentative track (unless
//   it overlaps an updated track by birth_suppression_iou: a fragment of a
//   tracked object); tentative becomes confirmed after confirm_hits hits in
//   its first confirm_window_s seconds (M hits in a time window), else it is
//   deleted; a confirmed track coasts on its prediction while its last hit
//   is at most max_coast_s old and is deleted after. Times, not frame
//   counts: a dropped frame is no frame of evidence, and the filter is
//   already predicted over the real dt.
// - out of room: detections beyond cap::kMaxMotionClusters are dropped, a
//   birth into a full table (cap::kMaxTracks) is refused; both are counted
//   (TrackerCounters), existing tracks are never evicted for a newcomer.
// Pure, deterministic (ties go to the lowest index), no heap.
#pragma once
#include <cstddef>
#include <cstdint>

#include "algo/tracking/box_kalman.hpp"
#include "algo/common/capacities.hpp"
#include "core/fixed_vector.hpp"
#include "algo/common/geometry.hpp"
#include "core/span.hpp"

namespace loom {

inline constexpr int kMaxAssignmentSize =
    cap::kMaxTracks > cap::kMaxMotionClusters ? cap::kMaxTracks : cap::kMaxMotionClusters;

struct MultiTargetTrackerConfig {
  BoxKalmanConfig filter{};
  // Mahalanobis gate on d2 (chi-square, 4 dof). 13.28 is the 0.99 quantile:
  // a true detection falls outside it once in a hundred frames under the
  // model, and a coasting track then still has the fallback gate.
  double gate_chi2 = 13.28;
  // Fallback gate (see above). 0.3 IoU is the usual "same object" overlap;
  // half the box's geometric-mean size keeps small boxes, whose IoU is
  // fragile under one-pixel shifts, associable.
  bool fallback_enabled = true;
  double fallback_min_iou = 0.3;
  double fallback_centre_radius_rel = 0.5;
  // Confirmation: confirm_hits detections within confirm_window_s of the
  // birth (the birth's included). 3 hits within 0.15 s (3 of the 5 frames
  // 0 .. 133 ms at 30 Hz): a single spurious cluster, or two in a row, never
  // reports; a real target reports within a tenth of a second.
  int confirm_hits = 3;
  double confirm_window_s = 0.15;
  // How long a confirmed track survives on its prediction after its last
  // hit. 0.18 s (5 missed frames at 30 Hz, with half a period of margin on
  // the frame clock): the detector loses a target for a few frames when its
  // motion matches the background's (seed 001, III.1.b.iii); the tracks
  // must survive at least 3 missing frames (docs/tracking.md).
  double max_coast_s = 0.18;
  // An unmatched detection that overlaps a track updated this frame by at
  // least this IoU is a fragment of that object, not a new one.
  double birth_suppression_iou = 0.5;
};

// One confirmed track, as reported each frame.
struct TrackReport {
  std::uint32_t id = 0;  // unique, increasing with birth order, never reused
  float cx_px = 0, cy_px = 0, w_px = 0, h_px = 0;  // updated box, or predicted when coasting
  // The detection box associated with the track this frame (px; when
  // `updated`): the measurement itself, before the box filter. A consumer
  // that filters again (the obstacle state estimator) takes this one, whose
  // errors are the detector's, not the box filter's correlated ones.
  float detected_cx_px = 0, detected_cy_px = 0, detected_w_px = 0, detected_h_px = 0;
  float vx_pxps = 0, vy_pxps = 0;                  // image velocity of the centre
  float expansion_rate_per_s = 0;                  // d ln sqrt(w h) / dt
  float time_to_contact_s = -1;                    // 1 / expansion rate when > 0, else -1
  // Standard deviation of the centre (px, the filter's covariance, RMS of x
  // and y): how far a coasting prediction may be off.
  float centre_std_px = 0;
  int hits = 0;        // frames with an associated detection, since birth
  int misses = 0;      // consecutive frames without one (0 when updated this frame)
  int age_frames = 0;  // frames since birth, the birth frame counting 1
  float age_s = 0;     // time since birth (s)
  float since_hit_s = 0;  // time since the last hit (s; 0 when updated this frame)
  bool updated = false;  // false: coasting, the box is the prediction
  BoundingBox box() const;
};

using TrackReports = FixedVector<TrackReport, static_cast<std::size_t>(cap::kMaxTracks)>;

// Visible counts of everything the tracker refused or dropped, since construction or reset().
struct TrackerCounters {
  std::uint32_t frames = 0;                 // accepted step() calls
  std::uint32_t refused_frames = 0;         // non-finite or non-increasing timestamps
  std::uint32_t rejected_detections = 0;    // non-finite box, or width or height <= 0
  std::uint32_t dropped_detections = 0;     // beyond cap::kMaxMotionClusters in one frame
  std::uint32_t births = 0;
  std::uint32_t refused_births = 0;         // the track table was full
  std::uint32_t suppressed_births = 0;      // fragments of an updated track
  std::uint32_t confirmations = 0;
  std::uint32_t deletions = 0;
  std::uint32_t fallback_associations = 0;  // pairs admitted by the IoU / centre gate
};

class MultiTargetTracker {
 public:
  MultiTargetTracker() = default;
  explicit MultiTargetTracker(const MultiTargetTrackerConfig& config) : config_(config) {}

  // One frame: predict every track to t_s, associate `detections` (image
  // boxes, px), update, run the lifecycle, and write the confirmed tracks to
  // `out` in id order. t_s must be finite and greater than the previous
  // frame's; otherwise nothing changes, `out` is cleared, the frame is
  // counted as refused and the answer is false.
  bool step(double t_s, Span<const BoundingBox> detections, TrackReports* out);
  void reset();

  const MultiTargetTrackerConfig& config() const { return config_; }
  const TrackerCounters& counters() const { return counters_; }
  std::size_t track_count() const { return tracks_.size(); }  // tentative and confirmed

 private:
  struct Track {
    BoxKalman filter;
    BoxMeasurement detection = BoxMeasurement::Zero();  // this frame's, when updated
    std::uint32_t id = 0;
    double birth_t_s = 0, last_hit_t_s = 0;
    int hits = 0, misses = 0, age_frames = 0;
    bool confirmed = false;
    bool updated = false;
  };
  using Detections = FixedVector<BoxMeasurement, static_cast<std::size_t>(cap::kMaxMotionClusters)>;

  void collect(Span<const BoundingBox> detections, Detections* valid);
  void associate(const Detections& dets, int* track_to_det);
  void apply(double t_s, const Detections& dets, const int* track_to_det, bool* det_taken);
  void run_lifecycle(double t_s);
  void give_birth(double t_s, const Detections& dets, const bool* det_taken);
  void report(double t_s, TrackReports* out) const;
  bool confirmable(const Track& t, double t_s) const;

  MultiTargetTrackerConfig config_{};
  TrackerCounters counters_{};
  FixedVector<Track, static_cast<std::size_t>(cap::kMaxTracks)> tracks_;
  std::uint32_t next_id_ = 1;
  double last_t_s_ = 0.0;
  bool have_time_ = false;
  // Scratch for the assignment, kept here so step() holds nothing large on the stack.
  double cost_[kMaxAssignmentSize * kMaxAssignmentSize] = {};
  std::uint8_t fallback_[kMaxAssignmentSize * kMaxAssignmentSize] = {};
};

// Minimum-cost perfect assignment on a square n x n matrix (row-major,
// cost[r * n + c]), Hungarian method with potentials (Kuhn-Munkres in the
// shortest-augmenting-path form). Writes row_to_col[r] for r < n. False when
// n is outside 0..kMaxAssignmentSize, a span is too small or a cost is not
// finite. Exact; ties go to the lowest column index.
bool min_cost_assignment(Span<const double> cost, int n, Span<int> row_to_col);

// Intersection over union of two boxes (0 for disjoint or empty ones).
double box_iou(const BoundingBox& a, const BoundingBox& b);

}  // namespace loom
