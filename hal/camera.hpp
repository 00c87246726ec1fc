// HAL: a camera delivers 8-bit grey frames into buffers the caller owns
// (firmware's frame pool), with a monotonic timestamp. One port per folder:
// hal/sim (recorded frames), hal/linux (V4L2, later).
#pragma once
#include <cstdint>

#include "core/image_view.hpp"

namespace loom::hal {

enum class CameraStatus : std::uint8_t {
  kOk,           // a frame was written
  kNotReady,     // nothing new yet; try again next tick
  kEndOfStream,  // a recording ran out
  kError,        // a frame could not be read; last_error() says why, the stream goes on
};

const char* to_string(CameraStatus status);

struct CameraFrame {
  GreyImageView image;          // view of the destination buffer
  std::int64_t timestamp_us = 0;
  std::uint32_t sequence = 0;   // 0, 1, 2 ... frames delivered
  std::int64_t source_id = -1;  // recording: the N of frame_N; live: driver frame counter
  int label = -1;               // recording with labels.txt: 0/1; otherwise -1
};

class Camera {
 public:
  Camera() = default;
  Camera(const Camera&) = delete;
  Camera& operator=(const Camera&) = delete;
  virtual ~Camera() = default;

  virtual int width_px() const = 0;
  virtual int height_px() const = 0;
  // Writes the next frame into `destination` (at least width x height).
  virtual CameraStatus next_frame(const MutableGreyImage& destination, CameraFrame* out) = 0;
  // Human-readable reason for the last kError, "" otherwise.
  virtual const char* last_error() const = 0;
};

}  // namespace loom::hal
