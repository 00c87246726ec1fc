// Simulation port: a camera that fails on purpose. It wraps any hal::Camera
// (the closed loop's SimCamera) and, while a fault is set, changes what the
// firmware receives (docs/faults.md, "Injection"):
//   kStall      nothing: kNotReady every call, the sensor captures nothing
//               (the capture index stands still)
//   kFrozen     the last good frame again, byte for byte, with a new time
//               and capture index (a driver that repeats its buffer)
//   kDrop       the sensor captures, the frame never arrives: kNotReady, and
//               the next delivered frame's capture index jumps
//   kCorrupt    alternately garbled bytes (a seeded xorshift fill) and a
//               frame half as wide as configured (a wrong format)
//   kDark       every pixel divided by 32 (an iris closed, lights out)
//   kSaturated  255 - (255 - p) / 32 (the sun in the lens)
// The capture index is the wrapper's own (one per sensor capture). The
// last good frame is kept in a buffer sized at construction.
#pragma once
#include <cstdint>
#include <vector>

#include "hal/camera.hpp"

namespace loom::hal::sim {

enum class CameraFault : std::uint8_t { kNone, kStall, kFrozen, kDrop, kCorrupt, kDark, kSaturated };

class FaultCamera final : public hal::Camera {
 public:
  FaultCamera(hal::Camera& inner, std::uint64_t seed);
  int width_px() const override { return inner_.width_px(); }
  int height_px() const override { return inner_.height_px(); }
  hal::CameraStatus next_frame(const MutableGreyImage& destination, hal::CameraFrame* out) override;
  const char* last_error() const override { return inner_.last_error(); }

  void set_fault(CameraFault fault) { fault_ = fault; }
  CameraFault fault() const { return fault_; }
  std::uint32_t faulted_frames() const { return faulted_frames_; }

 private:
  void keep(const hal::CameraFrame& frame);
  void garble(const MutableGreyImage& frame);

  hal::Camera& inner_;
  CameraFault fault_ = CameraFault::kNone;
  std::vector<std::uint8_t> last_good_;  // width x height, packed
  bool have_last_good_ = false;
  std::int64_t capture_index_ = 0;
  std::uint64_t rng_;
  std::uint32_t faulted_frames_ = 0;
  std::uint32_t corrupt_toggle_ = 0;
};

}  // namespace loom::hal::sim
