// Pyramidal Lucas-Kanade with the bi-directional check, seed 001, section
// III.1.a.ii, for both kinds of points the detector tracks: the background
// corners c_{t-1} (a.ii) and the points on B carried to F_{t-1} (b.ii, L_t):
//
//     M_t = argmin_M sum_{s in N(c_{t-1})} |X_t(s + M) - X_{t-1}(s)|^2,
//     kept when ||M_t + (M_t)^-1|| is small
//
// (cv::calcOpticalFlowPyrLK forward, then back from where it ended; a track
// is kept when the round trip ends within forward_backward_max_px of its
// start and the forward end is inside the image).
// Departure from the seed, and why: predicted starts. With a guess (where
// each point is expected in the second frame) the forward search starts
// there and uses fewer pyramid levels; the backward pass starts at the
// point itself, where a consistent track must return
// (MotionDetectorConfig::lk_predicted_max_level, docs/moving-obstacles.md,
// "Predicted starts").
// The pyramids (FlowPyramid) are built once per frame, in arena memory
// (frame_ring.hpp), and used by every LK call on that frame.
#pragma once
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "algo/common/capacities.hpp"
#include "algo/common/geometry.hpp"
#include "algo/motion/motion_detector_config.hpp"
#include "core/byte_arena.hpp"
#include "core/foreign_call_observer.hpp"
#include "core/image_view.hpp"

namespace loom {

// An LK pyramid in OpenCV's layout (cv::buildOpticalFlowPyramid), as
// cv::Mat headers over arena memory: each level the interior of a buffer
// bordered by the LK window, so OpenCV writes it in place.
struct FlowPyramid {
  std::vector<cv::Mat> mats;        // headers over arena memory
  int levels = 0;                   // above the base
  bool derivatives = false;         // interleaved image / gradient levels (OpenCV's layout)
  std::vector<std::uint8_t*> data;  // the arena address of each, to detect reallocation
};

// The pyramid levels buildOpticalFlowPyramid makes for this size: it stops
// once the next level would not exceed the window.
int flow_pyramid_levels(int w, int h, int window_px, int max_level);

// Arena bytes of one pyramid: each level bordered by the window on every
// side, 1 byte a pixel for the image and 4 (two int16 derivatives) for the gradient.
std::size_t flow_pyramid_bytes(int w, int h, int window_px, int levels, bool derivatives);

// Carves the levels of a w x h pyramid (initialisation only); false when
// the arena has no room.
bool carve_flow_pyramid(ByteArena* arena, int w, int h, int window_px, int levels, bool derivatives,
                        FlowPyramid* pyramid);

// Builds the pyramid of `frame` into its arena buffers; returns the levels
// OpenCV had to reallocate (they still work, on the heap; should be 0).
std::uint32_t build_flow_pyramid(const GreyImageView& frame, int window_px, FlowPyramid* pyramid);

class LkTracker {
 public:
  // The LK settings of `config` for images width_px x height_px with
  // `levels` pyramid levels above the base.
  void init(const MotionDetectorConfig& config, int width_px, int height_px, int levels);
  // Where OpenCV's calls are reported (nullable), for the current frame.
  void set_observer(ForeignCallObserver* observer) { observer_ = observer; }

  // LK from pyramid a to b for `n` points (at most cap::kMaxFlowPoints),
  // then back; writes the forward positions and whether each passed both
  // directions and the check; returns how many did. `guess` (nullable):
  // where each point is expected in b; the search then starts there
  // (else from the unmoved points). `levels` >= 0: the pyramid levels
  // above the base the search uses (at most the pyramid's); -1: every level.
  int track(const FlowPyramid& a, const FlowPyramid& b, const Point2f* from, int n, Point2f* to, std::uint8_t* ok,
            double min_eigen, int window_px, const Point2f* guess = nullptr, int levels = -1);
  // track() in its two halves, for a caller that needs the check on only
  // some of its tracks (moving_points.hpp): the forward pass alone (ok[i]:
  // LK's status and the end inside the image), then the check on the
  // tracks whose ok[i] is set (cleared where the track back fails or ends
  // farther than forward_backward_max_px from its start; `predicted`: the
  // backward search starts at from[i], as track() does with a guess). A
  // point's result does not depend on the other points of the call, so
  // track_forward + check_back on a subset gives that subset what track()
  // gives it. Both return how many ok[] they leave set.
  int track_forward(const FlowPyramid& a, const FlowPyramid& b, const Point2f* from, int n, Point2f* to,
                    std::uint8_t* ok, double min_eigen, int window_px, const Point2f* guess = nullptr, int levels = -1);
  int check_back(const FlowPyramid& a, const FlowPyramid& b, const Point2f* from, const Point2f* to, int n,
                 std::uint8_t* ok, double min_eigen, int window_px, bool predicted, int levels = -1);

 private:
  int max_iterations_ = 20;
  double epsilon_px_ = 0.03;
  double forward_backward_max_px_ = 1.0;
  int width_px_ = 0, height_px_ = 0;
  int levels_ = 0;
  ForeignCallObserver* observer_ = nullptr;
  // Scratch: back-tracked points, OpenCV's status and error per point; the
  // gathered subset of check_back (its forward ends and their indices).
  Point2f back_[cap::kMaxFlowPoints] = {};
  Point2f sub_to_[cap::kMaxFlowPoints] = {};
  int sub_index_[cap::kMaxFlowPoints] = {};
  std::uint8_t status_fwd_[cap::kMaxFlowPoints] = {};
  std::uint8_t status_bwd_[cap::kMaxFlowPoints] = {};
  float error_[cap::kMaxFlowPoints] = {};
};

}  // namespace loom
