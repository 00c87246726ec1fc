// Seed 000, section 3.1 (Algorithm 1, line 8): detect keypoints and compute
// their descriptors inside the ROI. SIFT as in the paper; ORB, BRISK and
// AKAZE selectable (the paper's future work names FAST-BRIEF and BRISK).
// Departures: each frame is described once and kept (the paper describes
// both frames at every step); the strongest keypoints are kept up to the
// capacity, so the cost is bounded; SIFT keypoints may be described by the
// grid descriptor (grid_descriptor.hpp) instead of OpenCV's.
#pragma once
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <vector>

#include "algo/expansion/features.hpp"
#include "core/foreign_call_observer.hpp"
#include "algo/expansion/dog_detector.hpp"
#include "algo/expansion/grid_descriptor.hpp"
#include "core/image_view.hpp"

namespace loom {

// Who finds SIFT's keypoints when they get the grid descriptor.
enum class SiftDetector : std::uint8_t {
  kOpenCv,     // cv::SIFT::detect
  kSplitBlur,  // dog_detector.hpp: cv::SIFT's detector on its own sampling, octave -1's blurs split
};

// How SIFT keypoints are described.
enum class SiftDescriptor : std::uint8_t {
  kOpenCv,         // cv::SIFT's own (the paper)
  kGridHistogram,  // grid_descriptor.hpp: the same layout, 8-bit, at about a third of the cost
};

struct FeatureConfig {
  FeatureKind kind = FeatureKind::kSift;
  // The strongest kept (<= cap::kMaxKeypointsPerFrame). A compute budget,
  // not a detection threshold: matching costs rungs x N^2 distances, and at
  // 300 a texture-rich 640x480 view detects in about 10 ms (16 ms at 500),
  // leaving the frame period room for the motion task. The development
  // frames have 97-225 keypoints (median per sequence): they are not cut.
  int max_keypoints = 300;
  // OpenCV default 0.04. Low-texture obstacles (a glass wall, a dark car,
  // a walker's jacket) give few keypoints: every value from 0.01 to 0.03
  // scores the same on the development data, 0.035 loses both approaches
  // of himax/test_2. 0.02 is the middle of that range.
  double sift_contrast_threshold = 0.02;
  // Departure: the default describes SIFT's keypoints with the grid
  // descriptor (the frame is then detected by OpenCV but not described by
  // it); the score is the same with kOpenCv, the time per frame is not.
  SiftDescriptor sift_descriptor = SiftDescriptor::kGridHistogram;
  // Who finds SIFT's keypoints when they get the grid descriptor (kOpenCv
  // descriptors, the paper, always come with OpenCV's detector).
  // kSplitBlur: dog_detector.hpp, cv::SIFT's detector on cv::SIFT's
  // sampling (octave -1 on the doubled grid), octave -1's blurs as one
  // filter of the input each: 99.7 % of cv::SIFT's keypoints
  // (test_dog_detector.cpp), the detect task 20 % cheaper. Not the
  // default: on the rendered frontal set one approach of 30 is flagged
  // early and one passing frame more is flagged (seeds 1-5), so not every
  // figure holds (docs/size-expansion-detector.md, "The detector's scale
  // space").
  SiftDetector sift_detector = SiftDetector::kOpenCv;
  double sift_edge_threshold = 10.0;
  int sift_octave_layers = 3;          // Lowe's (and OpenCV's) 3 scales per octave
  int orb_fast_threshold = 12;
  int brisk_threshold = 25;
  double akaze_threshold = 0.0008;
};

// The split-blur detector's storage, carved by the caller: its scale
// space (DogDetector::storage_floats), the keypoints that pass its tests
// (DogDetector::candidate_storage) and the strongest kept (max_keypoints).
struct DogBuffers {
  int width_px = 0, height_px = 0;  // the largest image described
  Span<float> scale_space;
  Span<DogKeypoint> candidates;
  Span<DogKeypoint> kept;
};

class FeatureFrontend {
 public:
  // Creates the OpenCV detector and reserves scratch (initialisation only).
  // `mat_allocator` (nullable) backs the descriptor matrix with a pool.
  // `pyramid_storage` (box_pyramid_floats of the largest ROI) is needed by
  // the grid descriptor only.
  // `dog` (carved for the largest image described) is needed by kSplitBlur only.
  bool init(const FeatureConfig& config, cv::MatAllocator* mat_allocator,
            Span<float> pyramid_storage = Span<float>(), const DogBuffers& dog = DogBuffers{});

  static bool uses_own_detector(const FeatureConfig& config) {
    return config.kind == FeatureKind::kSift && config.sift_descriptor == SiftDescriptor::kGridHistogram &&
           config.sift_detector == SiftDetector::kSplitBlur;
  }
  static DogConfig dog_config(const FeatureConfig& config);

  // Describes `roi` into `out` (its storage must hold max_keypoints).
  // Returns false when the image or storage is unusable.
  bool describe(const GreyImageView& roi, FeatureFrame* out, ForeignCallObserver* observer);

  int descriptor_bytes() const { return descriptor_bytes_; }
  bool binary() const { return binary_; }

 private:
  bool describe_grid(const GreyImageView& roi, std::size_t capacity, FeatureFrame* out, ForeignCallObserver* observer);
  // Keypoint i of `out` and its grid descriptor on this frame's pyramid.
  void write_grid_keypoint(int i, const GridKeypoint& k, float response, FeatureFrame* out) const;

  FeatureConfig config_;
  cv::Ptr<cv::Feature2D> detector_;
  std::vector<cv::KeyPoint> keypoints_;  // reserved at init; OpenCV fills it
  cv::Mat descriptors_;
  Span<float> pyramid_storage_;
  DogDetector dog_;
  Span<DogKeypoint> dog_kept_;
  bool own_detector_ = false;
  BoxPyramid pyramid_{};
  bool grid_ = false;  // SIFT keypoints, grid descriptor
  int descriptor_bytes_ = 0;
  bool binary_ = false;
};

}  // namespace loom
