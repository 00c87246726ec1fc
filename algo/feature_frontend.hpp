// Seed 000, section 3.1 (Algorithm 1, line 8): detect keypoints and compute
// their descriptors inside the ROI. SIFT as in the paper; ORB, BRISK and
// AKAZE selectable (the paper's future work names FAST-BRIEF and BRISK).
// Departure: each frame is described once and kept (the paper describes
// both frames at every step); the strongest keypoints are kept up to the
// capacity, so the cost is bounded.
#pragma once
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <vector>

#include "algo/features.hpp"
#include "algo/foreign_call_observer.hpp"
#include "algo/image_view.hpp"

namespace loom {

struct FeatureConfig {
  FeatureKind kind = FeatureKind::kSift;
  int max_keypoints = 500;             // strongest kept (<= cap::kMaxKeypointsPerFrame)
  double sift_contrast_threshold = 0.03;  // OpenCV default 0.04; lower keeps dim indoor frames usable
  double sift_edge_threshold = 10.0;
  int orb_fast_threshold = 12;
  int brisk_threshold = 25;
  double akaze_threshold = 0.0008;
};

class FeatureFrontend {
 public:
  // Creates the OpenCV detector and reserves scratch (initialisation only).
  // `mat_allocator` (nullable) backs the descriptor matrix with a pool.
  bool init(const FeatureConfig& config, cv::MatAllocator* mat_allocator);

  // Describes `roi` into `out` (its storage must hold max_keypoints).
  // Returns false when the image or storage is unusable.
  bool describe(const GreyImageView& roi, FeatureFrame* out, ForeignCallObserver* observer);

  int descriptor_bytes() const { return descriptor_bytes_; }
  bool binary() const { return binary_; }

 private:
  FeatureConfig config_;
  cv::Ptr<cv::Feature2D> detector_;
  std::vector<cv::KeyPoint> keypoints_;  // reserved at init; OpenCV fills it
  cv::Mat descriptors_;
  int descriptor_bytes_ = 0;
  bool binary_ = false;
};

}  // namespace loom
