// Seed 000, Algorithm 1. See expansion_detector.hpp.
#include "algo/expansion/expansion_detector.hpp"

#include "algo/expansion/image_downscale.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace loom {

ExpansionDetectorConfig ExpansionDetectorConfig::paper() {
  ExpansionDetectorConfig c;
  // Section 3.1: SIFT, detected and described by OpenCV. The detector's
  // thresholds (which the paper does not give) stay those of the default
  // mode, so that the two modes differ in method, not in keypoints.
  c.features.kind = FeatureKind::kSift;
  c.features.sift_descriptor = SiftDescriptor::kOpenCv;
  c.match_ratio = 0.28f;
  c.mutual_check = true;  // "MatchSymKeypoints"
  c.match_gate_fraction = 0.0f;
  c.interval_frames = 1;
  c.max_interval_frames = 1;
  c.interval_s = 0.0;
  c.growth_margin = 0.0f;
  c.ttc_threshold_s = 0.0;
  c.relative_ttc_threshold_s = 0.0;
  c.fill_ttc_threshold_s = 0.0;
  c.expansion_consensus = false;
  c.require_in_path = false;
  c.noise_sigmas = 0.0;
  c.min_kept_points = 3;
  c.min_hull_fraction = 0.0;
  c.confirm_window_frames = 1;
  c.confirm_min_frames = 1;
  c.release_frames = 0;
  c.max_describe_width_px = 0;
  return c;
}

namespace {

// Judged on the interval as init() clamps it, so that sizing the arena and
// initialising agree (an interval of 0 is clamped to 1 and may make a paper mode).
bool paper_mode(const ExpansionDetectorConfig& c) {
  return std::clamp(c.interval_frames, 1, cap::kFeatureHistoryFrames - 1) == 1 && c.max_interval_frames <= 1 && c.interval_s <= 0 && !c.expansion_consensus &&
         c.match_gate_fraction <= 0;
}

std::size_t frame_storage_bytes() {
  return std::size_t(cap::kMaxKeypointsPerFrame) * (sizeof(Keypoint) + std::size_t(cap::kMaxDescriptorBytes)) + 64;
}

bool carve_frame(ByteArena* arena, FeatureFrame* f) {
  f->keypoint_storage = arena->allocate_array<Keypoint>(cap::kMaxKeypointsPerFrame);
  f->descriptor_storage =
      Span<std::uint8_t>(static_cast<std::uint8_t*>(arena->allocate(
                             std::size_t(cap::kMaxKeypointsPerFrame) * cap::kMaxDescriptorBytes, 16)),
                         std::size_t(cap::kMaxKeypointsPerFrame) * cap::kMaxDescriptorBytes);
  return !f->keypoint_storage.empty() && f->descriptor_storage.data() != nullptr;
}

bool uses_grid_descriptor(const ExpansionDetectorConfig& c) {
  return c.features.kind == FeatureKind::kSift && c.features.sift_descriptor == SiftDescriptor::kGridHistogram;
}

}  // namespace

std::size_t ExpansionDetector::arena_bytes_needed(const ExpansionDetectorConfig& config, int width_px, int height_px) {
  std::size_t bytes = std::size_t(cap::kFeatureHistoryFrames) * frame_storage_bytes();
  // The grid descriptor's pyramid, sized for the whole image (the ROI is smaller).
  if (uses_grid_descriptor(config)) bytes += box_pyramid_floats(width_px, height_px) * sizeof(float) + 64;
  if (FeatureFrontend::uses_own_detector(config.features)) {
    // The scale space of the image described: the ROI, reduced as init() reduces it.
    const PixelRect roi = diagonal_fov_roi(
        intrinsics_from_diagonal_fov(std::max(width_px, 1), std::max(height_px, 1), config.camera_fov_diag_deg),
        config.roi_fov_diag_deg);
    const int factor = downscale_factor(roi.width, config.max_describe_width_px);
    bytes += DogDetector::storage_floats(std::max(roi.width / factor, 1), std::max(roi.height / factor, 1),
                                         FeatureFrontend::dog_config(config.features)) *
                 sizeof(float) + 64;
    bytes += (DogDetector::candidate_storage(cap::kMaxKeypointsPerFrame) + std::size_t(cap::kMaxKeypointsPerFrame)) *
                 sizeof(DogKeypoint) + 128;
  }
  bytes += std::size_t(cap::kMaxMatches) * (sizeof(FeatureMatch) + sizeof(float) + sizeof(std::int16_t)) + 64;
  if (paper_mode(config)) bytes += frame_storage_bytes() + std::size_t(width_px) * std::size_t(height_px) + 64;
  bytes += std::size_t(width_px) * std::size_t(height_px) / 4 + 64;  // reduced ROI (factor >= 2 when used)
  return bytes;
}

bool ExpansionDetector::config_problem(const ExpansionDetectorConfig& config, int width_px, int height_px, char* why,
                                       std::size_t why_size) {
  char unused[1];
  if (why == nullptr || why_size == 0) {
    why = unused;
    why_size = sizeof unused;
  }
  if (!std::isfinite(config.nominal_frame_rate_hz) || config.nominal_frame_rate_hz <= 0.0) {
    std::snprintf(why, why_size, "the detector's frame rate %g Hz is not a positive number", config.nominal_frame_rate_hz);
    return true;
  }
  if (width_px <= 0 || height_px <= 0 || width_px > cap::kMaxImageWidth_px || height_px > cap::kMaxImageHeight_px) {
    std::snprintf(why, why_size, "frames of %dx%d px; the detector takes 1 to %d x 1 to %d px", width_px, height_px,
                  cap::kMaxImageWidth_px, cap::kMaxImageHeight_px);
    return true;
  }
  const PixelRect roi = diagonal_fov_roi(intrinsics_from_diagonal_fov(width_px, height_px, config.camera_fov_diag_deg),
                                         config.roi_fov_diag_deg);
  if (roi.width < 16 || roi.height < 16) {
    std::snprintf(why, why_size,
                  "the detector's region of interest (%.4g deg of the camera's %.4g deg diagonal field of view) is "
                  "%dx%d px in %dx%d px frames; it needs at least 16x16 px: larger frames, or a camera field of view "
                  "closer to %.4g deg",
                  config.roi_fov_diag_deg, config.camera_fov_diag_deg, roi.width, roi.height, width_px, height_px,
                  config.roi_fov_diag_deg);
    return true;
  }
  return false;
}

bool ExpansionDetector::init(const ExpansionDetectorConfig& config, int width_px, int height_px, ByteArena* arena,
                             cv::MatAllocator* mat_allocator, ForeignCallObserver* observer) {
  ready_ = false;
  config_ = config;
  config_.interval_frames = std::clamp(config.interval_frames, 1, cap::kFeatureHistoryFrames - 1);
  config_.max_interval_frames = std::clamp(config.max_interval_frames, config_.interval_frames, cap::kFeatureHistoryFrames - 1);
  config_.release_frames = std::max(0, config.release_frames);
  config_.confirm_window_frames = std::clamp(config.confirm_window_frames, 1, cap::kDetectionHistoryFrames);
  config_.confirm_min_frames = std::clamp(config.confirm_min_frames, 1, config_.confirm_window_frames);
  if (config_problem(config_, width_px, height_px, nullptr, 0)) return false;
  width_px_ = width_px;
  height_px_ = height_px;
  observer_ = observer;
  const PinholeIntrinsics intrinsics = intrinsics_from_diagonal_fov(width_px, height_px, config_.camera_fov_diag_deg);
  roi_ = diagonal_fov_roi(intrinsics, config_.roi_fov_diag_deg);
  roi_intrinsics_ = intrinsics;
  roi_intrinsics_.cx_px -= roi_.x;
  roi_intrinsics_.cy_px -= roi_.y;
  roi_intrinsics_.width_px = roi_.width;
  roi_intrinsics_.height_px = roi_.height;
  describe_factor_ = downscale_factor(roi_.width, config_.max_describe_width_px);
  int described_w = roi_.width, described_h = roi_.height;
  if (describe_factor_ > 1) {
    described_w = roi_.width / describe_factor_;
    described_h = roi_.height / describe_factor_;
    auto* pixels = static_cast<std::uint8_t*>(arena->allocate(std::size_t(described_w) * described_h, 16));
    if (pixels == nullptr) return false;
    reduced_roi_ = MutableGreyImage{pixels, described_w, described_h, described_w};
  }
  Span<float> pyramid;
  if (uses_grid_descriptor(config_)) {
    pyramid = arena->allocate_array<float>(box_pyramid_floats(described_w, described_h));
    if (pyramid.empty()) return false;
  }
  DogBuffers dog;
  if (FeatureFrontend::uses_own_detector(config_.features)) {
    dog.width_px = described_w;
    dog.height_px = described_h;
    dog.scale_space = arena->allocate_array<float>(
        DogDetector::storage_floats(described_w, described_h, FeatureFrontend::dog_config(config_.features)));
    dog.candidates = arena->allocate_array<DogKeypoint>(DogDetector::candidate_storage(cap::kMaxKeypointsPerFrame));
    dog.kept = arena->allocate_array<DogKeypoint>(cap::kMaxKeypointsPerFrame);
    if (dog.scale_space.empty() || dog.candidates.empty() || dog.kept.empty()) return false;
  }
  if (!frontend_.init(config_.features, mat_allocator, pyramid, dog)) return false;
  for (FeatureFrame& f : ring_)
    if (!carve_frame(arena, &f)) return false;
  matches_ = arena->allocate_array<FeatureMatch>(cap::kMaxMatches);
  match_best_distance_ = arena->allocate_array<float>(cap::kMaxKeypointsPerFrame);
  match_best_ref_ = arena->allocate_array<std::int16_t>(cap::kMaxKeypointsPerFrame);
  if (matches_.empty() || match_best_distance_.empty() || match_best_ref_.empty()) return false;
  if (paper_mode(config_)) {
    if (!carve_frame(arena, &paper_previous_)) return false;
    auto* pixels = static_cast<std::uint8_t*>(arena->allocate(std::size_t(roi_.width) * roi_.height, 16));
    if (pixels == nullptr) return false;
    paper_previous_roi_ = MutableGreyImage{pixels, roi_.width, roi_.height, roi_.width};
  }
  reset();
  ready_ = true;
  return true;
}

void ExpansionDetector::reset() {
  ring_head_ = ring_count_ = 0;
  have_travel_dir_ = false;
  recent_head_ = recent_count_ = 0;
  have_confirmed_ = false;
  last_confirmed_t_s_ = 0.0;
  held_box_ = BoundingBox{};
  held_zones_ = FreeZones{};
  result_ = ExpansionResult{};
  result_.roi = roi_;
}

int ExpansionDetector::history_slots() const { return cap::kFeatureHistoryFrames; }

double ExpansionDetector::frame_period_s() const { return 1.0 / config_.nominal_frame_rate_hz; }

int ExpansionDetector::age_at_least(double t_s, double min_interval_s) const {
  for (int age = 1; age <= ring_count_; ++age) {
    const int idx = ((ring_head_ - age) % history_slots() + history_slots()) % history_slots();
    if (t_s - ring_[idx].t_s >= min_interval_s) return age;
  }
  return 0;
}

FeatureFrame* ExpansionDetector::slot_at_age(int age) {
  // ring_ holds ring_count_ frames before the current one; age 1 = previous.
  const int idx = ((ring_head_ - age) % history_slots() + history_slots()) % history_slots();
  return &ring_[idx];
}

FeatureFrame* ExpansionDetector::select_reference(double t_s) {
  if (config_.interval_s > 0.0) {
    for (int age = 1; age <= ring_count_; ++age) {
      FeatureFrame* f = slot_at_age(age);
      if (t_s - f->t_s >= config_.interval_s - 1e-9) return f;
    }
    return nullptr;  // not enough time covered yet
  }
  if (ring_count_ < config_.interval_frames) return nullptr;
  return slot_at_age(config_.interval_frames);
}

// The window is confirm_window_frames nominal periods of time ending at this
// frame (half a period of slack for timestamp jitter): at a uniform rate the
// last confirm_window_frames frames. A frame lost before detection is no
// state at all, neither for nor against: after a gap the window holds only
// the frames since, so confirmation waits for confirm_min_frames real states.
bool ExpansionDetector::update_hysteresis(bool state, double t_s) {
  recent_states_[recent_head_] = state;
  recent_t_s_[recent_head_] = t_s;
  recent_head_ = (recent_head_ + 1) % cap::kDetectionHistoryFrames;
  recent_count_ = std::min(recent_count_ + 1, cap::kDetectionHistoryFrames);
  const double window_s = (config_.confirm_window_frames - 0.5) * frame_period_s();
  int on = 0;
  for (int i = 0; i < recent_count_; ++i) on += recent_states_[i] && t_s - recent_t_s_[i] < window_s ? 1 : 0;
  return state && on >= config_.confirm_min_frames;
}

void ExpansionDetector::measure_pair(const FeatureFrame& reference, const FeatureFrame& current, double t_s,
                                     std::int64_t frame_index, ExpansionResult* out) {
  out->frame_index = frame_index;
  out->t_s = t_s;
  out->roi = roi_;
  out->keypoints = current.count;
  out->reference_frame_index = reference.frame_index;
  out->interval_s = t_s - reference.t_s;
  out->interval_frames = static_cast<int>(frame_index - reference.frame_index);
  MatchConfig mc;
  mc.ratio = config_.match_ratio;
  mc.mutual_check = config_.mutual_check;
  mc.max_displacement_px = config_.match_gate_fraction * std::hypot(float(roi_.width), float(roi_.height));
  const int n = match_features(reference, current, mc, MatchScratch{match_best_distance_, match_best_ref_}, matches_);
  const PairContext context = pair_context(reference, current);
  out->alarm_ttc_s = context.alarm_ttc_s;
  measure_expansion(reference, current, Span<const FeatureMatch>(matches_.data(), std::size_t(n)), config_,
                    float(roi_.width), float(roi_.height), &scratch_, out, context);
  if (reference.count == 0 || current.count == 0) out->skip = ExpansionSkip::kNoFeatures;
}

PairContext ExpansionDetector::pair_context(const FeatureFrame& reference, const FeatureFrame& current) const {
  PairContext context;
  double speed_mps = config_.assumed_speed_mps;
  if (config_.use_vehicle_state && reference.camera.valid && current.camera.valid) {
    context.roi_intrinsics = roi_intrinsics_;
    context.ego = pair_ego_motion(reference.camera, current.camera, context.roi_intrinsics);
    context.camera = current.camera;
    // Towards what is ahead: the velocity along the optical axis, when it
    // stands out of its estimate's error (noise_sigmas x velocity_sigma_mps):
    // below that the vehicle is as good as hovering, the direction of travel
    // is not known, and the image-only thresholds hold.
    speed_mps = context.ego.valid ? context.ego.velocity_camera_mps[2] : 0.0;
    if (!(speed_mps > config_.noise_sigmas * config_.velocity_sigma_mps)) {
      context.ego = PairEgoMotion{};
      speed_mps = 0.0;
    }
    // The smoothed direction of travel, while fresh, where it meets this frame.
    if (have_travel_dir_ && current.t_s - travel_dir_t_s_ <= config_.travel_direction_time_constant_s) {
      const double dir[3] = {travel_dir_ned_[0], travel_dir_ned_[1], travel_dir_ned_[2]};
      context.has_travel_focus =
          project_direction(current.camera, roi_intrinsics_, dir, 0.1, &context.travel_focus_px);
    }
  }
  context.corridor_half_width_m = config_.alarm.vehicle_radius_m + config_.alarm.safety_zone_m;
  const double t_alarm_s = alarm_time_s(config_.alarm, speed_mps, frame_period_s());
  // The flag must be up by t_alarm: the state is first seen up to one
  // frame after the time to contact crosses the threshold, and the
  // hysteresis raises the flag confirm_min_frames - 1 frames later.
  if (t_alarm_s > 0.0)
    context.alarm_ttc_s = t_alarm_s + config_.confirm_min_frames * frame_period_s() + config_.detection_lead_s;
  return context;
}

void ExpansionDetector::update_travel_direction(const FeatureFrame& current) {
  if (!result_.ego_evaluated || !current.camera.valid || result_.skip != ExpansionSkip::kNone) return;
  // The refined focus as a direction in NED.
  double dn[3];
  if (!pixel_direction_ned(current.camera, roi_intrinsics_, result_.ego_focus_px, dn)) return;
  const double dt_s = current.t_s - travel_dir_t_s_;
  const bool fresh = have_travel_dir_ && dt_s > 0 && dt_s <= config_.travel_direction_time_constant_s;
  const double alpha = fresh ? std::min(1.0, dt_s / config_.travel_direction_time_constant_s) : 1.0;
  double m[3], mn = 0;
  for (int i = 0; i < 3; ++i) {
    m[i] = (1.0 - alpha) * travel_dir_ned_[i] + alpha * dn[i];
    mn += m[i] * m[i];
  }
  mn = std::sqrt(mn);
  if (!(mn > 0)) return;
  for (int i = 0; i < 3; ++i) travel_dir_ned_[i] = static_cast<float>(m[i] / mn);
  have_travel_dir_ = true;
  travel_dir_t_s_ = current.t_s;
}

void ExpansionDetector::keep_better_trial() {
  const bool trial_ok = trial_.skip == ExpansionSkip::kNone;
  const bool kept_ok = result_.skip == ExpansionSkip::kNone;
  bool better;
  if (trial_ok != kept_ok) better = trial_ok;
  else if (trial_.state != result_.state) better = trial_.state;
  else better = trial_ok && trial_.margin > result_.margin;
  if (better) result_ = trial_;
}

void ExpansionDetector::describe_roi(const GreyImageView& roi_view, FeatureFrame* out) {
  if (describe_factor_ <= 1) {
    frontend_.describe(roi_view, out, observer_);
    return;
  }
  MutableGreyImage reduced = reduced_roi_;
  if (!downscale_box(roi_view, describe_factor_, &reduced)) {
    out->count = 0;
    return;
  }
  frontend_.describe(reduced.view(), out, observer_);
  // Back to ROI pixels: reduced pixel i covers [f i, f i + f), centred at f i + (f - 1) / 2.
  const float f = static_cast<float>(describe_factor_);
  const float centre = 0.5f * (f - 1.0f);
  for (int i = 0; i < out->count; ++i) {
    Keypoint& k = out->keypoint_storage[std::size_t(i)];
    k.x_px = k.x_px * f + centre;
    k.y_px = k.y_px * f + centre;
    k.size_px *= f;
  }
}

// Lines 9-14 for this frame: the pairs measured (paper mode: the previous
// frame described again; interval_s: one reference; otherwise the ladder).
// The best pair is left in result_; returns how many were measured.
int ExpansionDetector::evaluate_pairs(bool paper, const FeatureFrame* reference, const FeatureFrame& current_frame,
                                      double t_s, std::int64_t frame_index) {
  const FeatureFrame* current = &current_frame;
  int evaluated = 0;
  if (paper) {
    if (ring_count_ >= 1) {
      // The literal Algorithm 1: F_{t-1} is described again at this step.
      const FeatureFrame* previous = slot_at_age(1);
      frontend_.describe(paper_previous_roi_.view(), &paper_previous_, observer_);
      paper_previous_.t_s = previous->t_s;
      paper_previous_.frame_index = previous->frame_index;
      paper_previous_.camera = previous->camera;
      measure_pair(paper_previous_, *current, t_s, frame_index, &result_);
      ++evaluated;
    }
  } else if (config_.interval_s > 0.0) {
    if (reference != nullptr) {
      measure_pair(*reference, *current, t_s, frame_index, &result_);
      ++evaluated;
    }
  } else {
    // The interval ladder: interval_frames, 2x, 4x ... nominal frame periods,
    // in time. Rung k compares with the newest described frame at least
    // k - 1/2 periods older (half a period of slack for jitter): at a uniform
    // rate exactly the frame k back; after frames were lost, the pair spans
    // the gap and is measured over its real interval (the thresholds follow
    // dt). Rungs that land on the same frame are measured once. Matches only
    // get fewer with age: once a rung has too few growing matches for one
    // set, the older rungs are not tried.
    int previous_age = 0;
    for (int k = config_.interval_frames; k <= config_.max_interval_frames; k *= 2) {
      const int age = age_at_least(t_s, (k - 0.5) * frame_period_s());
      if (age == 0) break;  // no described frame that old yet
      if (age == previous_age) continue;
      previous_age = age;
      ExpansionResult* rung = evaluated == 0 ? &result_ : &trial_;
      measure_pair(*slot_at_age(age), *current, t_s, frame_index, rung);
      const bool exhausted = rung->growing < std::max(3, config_.min_kept_points);
      if (evaluated > 0) keep_better_trial();
      ++evaluated;
      if (exhausted) break;
    }
  }
  return evaluated;
}

void ExpansionDetector::apply_hysteresis_and_hold(double t_s) {
  // Hysteresis to raise the flag, a hold of release_frames nominal periods
  // (in time, half a period of slack) to drop it: at a uniform rate the
  // release_frames frames after the last confirmed one.
  const bool confirmed = update_hysteresis(result_.skip == ExpansionSkip::kNone && result_.state, t_s);
  result_.held = false;
  if (confirmed) {
    have_confirmed_ = true;
    last_confirmed_t_s_ = t_s;
    held_box_ = result_.obstacle_box;
    held_zones_ = result_.zones;
    result_.obstacle = true;
  } else {
    result_.obstacle =
        have_confirmed_ && t_s - last_confirmed_t_s_ < (config_.release_frames + 0.5) * frame_period_s();
    if (result_.obstacle) {
      result_.held = true;
      result_.obstacle_box = held_box_;
      result_.zones = held_zones_;
    }
    result_.hover = false;
  }

}

const ExpansionResult& ExpansionDetector::process(const GreyImageView& frame, double t_s, std::int64_t frame_index,
                                                  const CameraState& camera) {
  if (!ready_ || !frame.valid() || frame.width_px != width_px_ || frame.height_px != height_px_ ||
      !std::isfinite(t_s)) {
    // A refused frame changes nothing, the obstacle flag included: an
    // obstacle being held stays held (the safe side), and the decision
    // layer's staleness check covers a run of refused frames.
    ++bad_frames_;
    result_.frame_index = frame_index;
    result_.skip = ExpansionSkip::kBadFrame;
    return result_;
  }
  result_.frame_index = frame_index;
  result_.t_s = t_s;
  result_.roi = roi_;
  result_.state = result_.obstacle = result_.hover = result_.held = false;
  const GreyImageView roi_view = frame.crop(roi_.x, roi_.y, roi_.width, roi_.height);
  const bool paper = paper_mode(config_);

  // Line 8: describe the current frame once, into the ring's next slot.
  FeatureFrame* current = &ring_[ring_head_];
  // In seconds mode the slot being overwritten may be the only one old enough; fine, it is older still.
  FeatureFrame* reference = config_.interval_s > 0.0 ? select_reference(t_s) : nullptr;
  if (reference == current) reference = nullptr;
  describe_roi(roi_view, current);
  current->t_s = t_s;
  current->frame_index = frame_index;
  current->camera = camera;
  if (current->truncated) ++truncated_frames_;

  const int evaluated = evaluate_pairs(paper, reference, *current, t_s, frame_index);
  result_.intervals_evaluated = evaluated;
  if (evaluated == 0) {
    result_.frame_index = frame_index;
    result_.keypoints = current->count;
    result_.skip = ExpansionSkip::kWarmingUp;
    result_.reference_frame_index = -1;
    result_.alarm_ttc_s = 0;
    result_.matches = result_.growing = result_.kept = 0;
    result_.state = false;
  }

  update_travel_direction(*current);
  apply_hysteresis_and_hold(t_s);

  if (paper) {  // keep this frame's pixels to describe again next step
    for (int y = 0; y < roi_.height; ++y) std::memcpy(paper_previous_roi_.row(y), roi_view.row(y), std::size_t(roi_.width));
  }
  ring_head_ = (ring_head_ + 1) % history_slots();
  ring_count_ = std::min(ring_count_ + 1, history_slots() - 1);
  return result_;
}

}  // namespace loom
