// Seed 000, section 3.1. See feature_frontend.hpp.
#include "algo/expansion/feature_frontend.hpp"

#include <algorithm>
#include <cstring>

#include "algo/common/capacities.hpp"
#include "algo/common/image_view_cv.hpp"

namespace loom {

const char* to_string(FeatureKind kind) {
  switch (kind) {
    case FeatureKind::kSift: return "sift";
    case FeatureKind::kOrb: return "orb";
    case FeatureKind::kBrisk: return "brisk";
    case FeatureKind::kAkaze: return "akaze";
  }
  return "?";
}

DogConfig FeatureFrontend::dog_config(const FeatureConfig& config) {
  DogConfig d;
  d.layers_per_octave = config.sift_octave_layers;
  d.contrast_threshold = config.sift_contrast_threshold;
  d.edge_threshold = config.sift_edge_threshold;
  return d;  // base sigma 1.6 and input sigma 0.5: cv::SIFT's
}

bool FeatureFrontend::init(const FeatureConfig& config, cv::MatAllocator* mat_allocator, Span<float> pyramid_storage,
                           const DogBuffers& dog) {
  config_ = config;
  own_detector_ = uses_own_detector(config);
  pyramid_storage_ = pyramid_storage;
  grid_ = config.kind == FeatureKind::kSift && config.sift_descriptor == SiftDescriptor::kGridHistogram;
  config_.max_keypoints = std::clamp(config.max_keypoints, 8, cap::kMaxKeypointsPerFrame);
  switch (config_.kind) {
    case FeatureKind::kSift:
      detector_ = cv::SIFT::create(config_.max_keypoints, config_.sift_octave_layers, config_.sift_contrast_threshold,
                                   config_.sift_edge_threshold, 1.6);
      descriptor_bytes_ = grid_ ? kGridDescriptorBytes : 128 * 4;
      binary_ = false;
      break;
    case FeatureKind::kOrb:
      detector_ = cv::ORB::create(config_.max_keypoints, 1.2f, 8, 19, 0, 2, cv::ORB::HARRIS_SCORE, 19,
                                  config_.orb_fast_threshold);
      descriptor_bytes_ = 32;
      binary_ = true;
      break;
    case FeatureKind::kBrisk:
      detector_ = cv::BRISK::create(config_.brisk_threshold, 3, 1.0f);
      descriptor_bytes_ = 64;
      binary_ = true;
      break;
    case FeatureKind::kAkaze:
      detector_ = cv::AKAZE::create(cv::AKAZE::DESCRIPTOR_MLDB, 0, 3, static_cast<float>(config_.akaze_threshold));
      descriptor_bytes_ = 61;
      binary_ = true;
      break;
  }
  if (detector_.empty() || descriptor_bytes_ > cap::kMaxDescriptorBytes) return false;
  if (grid_ && pyramid_storage_.empty()) return false;
  if (own_detector_) {
    if (dog.kept.size() < std::size_t(config_.max_keypoints) ||
        !dog_.init(dog_config(config_), dog.width_px, dog.height_px, dog.scale_space, dog.candidates))
      return false;
    dog_kept_ = dog.kept;
  }
  // Room for what detectors find before the strongest are kept.
  keypoints_.reserve(std::size_t(cap::kMaxKeypointsPerFrame) * 8);
  if (mat_allocator != nullptr) descriptors_.allocator = mat_allocator;
  return true;
}

bool FeatureFrontend::describe(const GreyImageView& roi, FeatureFrame* out, ForeignCallObserver* observer) {
  out->count = 0;
  out->truncated = false;
  out->descriptor_bytes = descriptor_bytes_;
  out->binary = binary_;
  if (!roi.valid() || detector_.empty()) return false;
  const std::size_t capacity = std::min<std::size_t>(
      {out->keypoint_storage.size(), out->descriptor_storage.size() / std::size_t(descriptor_bytes_),
       std::size_t(config_.max_keypoints)});
  if (capacity == 0) return false;
  if (grid_) return describe_grid(roi, capacity, out, observer);
  {
    ForeignCallScope scope(observer);
    const cv::Mat image = as_mat_header(roi);
    keypoints_.clear();
    if (config_.kind == FeatureKind::kSift || config_.kind == FeatureKind::kOrb) {
      // Both keep their strongest max_keypoints themselves.
      detector_->detectAndCompute(image, cv::noArray(), keypoints_, descriptors_);
    } else {
      detector_->detect(image, keypoints_);
      if (keypoints_.size() > capacity) {
        out->truncated = true;
        cv::KeyPointsFilter::retainBest(keypoints_, static_cast<int>(capacity));
        keypoints_.resize(std::min(keypoints_.size(), capacity));
      }
      detector_->compute(image, keypoints_, descriptors_);
    }
  }
  const int n = std::min<int>(static_cast<int>(std::min<std::size_t>(keypoints_.size(), capacity)), descriptors_.rows);
  if (static_cast<std::size_t>(descriptors_.rows) > capacity) out->truncated = true;
  const std::size_t row_bytes = std::size_t(descriptor_bytes_);
  if (n > 0 && descriptors_.cols * static_cast<int>(descriptors_.elemSize()) != descriptor_bytes_) return false;
  for (int i = 0; i < n; ++i) {
    const cv::KeyPoint& k = keypoints_[std::size_t(i)];
    out->keypoint_storage[std::size_t(i)] = Keypoint{k.pt.x, k.pt.y, k.size, k.response};
    std::memcpy(out->descriptor_storage.data() + std::size_t(i) * row_bytes, descriptors_.ptr(i), row_bytes);
  }
  out->count = n;
  return true;
}

bool FeatureFrontend::describe_grid(const GreyImageView& roi, std::size_t capacity, FeatureFrame* out,
                                    ForeignCallObserver* observer) {
  if (!build_box_pyramid(roi, pyramid_storage_, &pyramid_)) return false;
  if (own_detector_) {
    // The strongest `capacity` by response, as cv::SIFT's nfeatures keeps them.
    int found = 0;
    const int n = dog_.detect(roi, Span<DogKeypoint>(dog_kept_.data(), capacity), &found);
    if (std::size_t(found) > capacity) out->truncated = true;
    for (int i = 0; i < n; ++i) {
      const DogKeypoint& k = dog_kept_[std::size_t(i)];
      write_grid_keypoint(i, GridKeypoint{k.x_px, k.y_px, k.size_px, k.angle_deg}, k.response, out);
    }
    out->count = n;
    return true;
  }
  {
    ForeignCallScope scope(observer);
    const cv::Mat image = as_mat_header(roi);
    keypoints_.clear();
    detector_->detect(image, keypoints_);  // SIFT keeps its strongest max_keypoints itself
    if (keypoints_.size() > capacity) {
      out->truncated = true;
      cv::KeyPointsFilter::retainBest(keypoints_, static_cast<int>(capacity));
    }
  }
  const int n = static_cast<int>(std::min(keypoints_.size(), capacity));
  for (int i = 0; i < n; ++i) {
    const cv::KeyPoint& k = keypoints_[std::size_t(i)];
    write_grid_keypoint(i, GridKeypoint{k.pt.x, k.pt.y, k.size, k.angle}, k.response, out);
  }
  out->count = n;
  return true;
}

void FeatureFrontend::write_grid_keypoint(int i, const GridKeypoint& k, float response, FeatureFrame* out) const {
  out->keypoint_storage[std::size_t(i)] = Keypoint{k.x_px, k.y_px, k.size_px, response};
  grid_descriptor(pyramid_, k, out->descriptor_storage.data() + std::size_t(i) * std::size_t(descriptor_bytes_));
}

}  // namespace loom
