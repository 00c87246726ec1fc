// See fault_camera.hpp.
#include "hal/sim/fault_camera.hpp"

#include <algorithm>

namespace loom::hal::sim {

FaultCamera::FaultCamera(hal::Camera& inner, std::uint64_t seed)
    : inner_(inner),
      last_good_(std::size_t(inner.width_px()) * std::size_t(inner.height_px())),
      rng_(seed | 1u) {}

void FaultCamera::keep(const hal::CameraFrame& frame) {
  const GreyImageView& v = frame.image;
  if (v.width_px != inner_.width_px() || v.height_px != inner_.height_px()) return;
  for (int y = 0; y < v.height_px; ++y)
    std::copy_n(v.row(y), v.width_px, last_good_.data() + std::size_t(y) * std::size_t(v.width_px));
  have_last_good_ = true;
}

void FaultCamera::garble(const MutableGreyImage& frame) {
  for (int y = 0; y < frame.height_px; ++y) {
    std::uint8_t* row = frame.row(y);
    for (int x = 0; x < frame.width_px; ++x) {
      rng_ ^= rng_ << 13;  // xorshift64
      rng_ ^= rng_ >> 7;
      rng_ ^= rng_ << 17;
      row[x] = static_cast<std::uint8_t>(rng_ >> 56);
    }
  }
}

hal::CameraStatus FaultCamera::next_frame(const MutableGreyImage& destination, hal::CameraFrame* out) {
  if (fault_ == CameraFault::kStall) return hal::CameraStatus::kNotReady;
  const hal::CameraStatus status = inner_.next_frame(destination, out);
  if (status != hal::CameraStatus::kOk) return status;
  out->capture_index = capture_index_++;
  if (fault_ == CameraFault::kNone) {
    keep(*out);
    return status;
  }
  ++faulted_frames_;
  const MutableGreyImage frame{destination.data, out->image.width_px, out->image.height_px, destination.stride_bytes};
  switch (fault_) {
    case CameraFault::kDrop: return hal::CameraStatus::kNotReady;
    case CameraFault::kFrozen:
      if (have_last_good_)
        for (int y = 0; y < frame.height_px; ++y)
          std::copy_n(last_good_.data() + std::size_t(y) * std::size_t(frame.width_px), frame.width_px, frame.row(y));
      break;
    case CameraFault::kCorrupt:
      if ((corrupt_toggle_++ & 1u) == 0) {
        garble(frame);
      } else {
        out->image.width_px = frame.width_px / 2;
      }
      break;
    case CameraFault::kDark:
      for (int y = 0; y < frame.height_px; ++y)
        for (int x = 0; x < frame.width_px; ++x) frame.row(y)[x] = static_cast<std::uint8_t>(frame.row(y)[x] / 32);
      break;
    case CameraFault::kSaturated:
      for (int y = 0; y < frame.height_px; ++y)
        for (int x = 0; x < frame.width_px; ++x)
          frame.row(y)[x] = static_cast<std::uint8_t>(255 - (255 - frame.row(y)[x]) / 32);
      break;
    case CameraFault::kNone:
    case CameraFault::kStall: break;
  }
  return status;
}

}  // namespace loom::hal::sim
