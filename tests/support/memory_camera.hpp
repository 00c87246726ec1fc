// A hal::Camera over frames held in memory (rendered before start-up), for
// tests that must not touch files in the measured loop. It plays the frames
// forward then backward, over and over (an approach, then a retreat), and
// can be told to end after a number of frames.
#pragma once
#include <cstring>
#include <vector>

#include "hal/camera.hpp"

namespace loom::test {

class MemoryCamera final : public hal::Camera {
 public:
  MemoryCamera(int w, int h, double rate_hz) : w_(w), h_(h), period_us_(static_cast<std::int64_t>(1e6 / rate_hz)) {}
  void add_frame(std::vector<std::uint8_t> pixels) { frames_.push_back(std::move(pixels)); }
  void set_limit(int frames) { limit_ = frames; }
  int width_px() const override { return w_; }
  int height_px() const override { return h_; }
  const char* last_error() const override { return ""; }
  hal::CameraStatus next_frame(const MutableGreyImage& dst, hal::CameraFrame* out) override {
    if (frames_.empty() || (limit_ >= 0 && delivered_ >= limit_)) return hal::CameraStatus::kEndOfStream;
    const int n = static_cast<int>(frames_.size());
    const int cycle = 2 * n - 2 > 0 ? 2 * n - 2 : 1;
    const int k = delivered_ % cycle;
    const int index = k < n ? k : cycle - k;
    for (int y = 0; y < h_; ++y)
      std::memcpy(dst.row(y), frames_[std::size_t(index)].data() + std::size_t(y) * std::size_t(w_), std::size_t(w_));
    out->image = GreyImageView{dst.data, w_, h_, dst.stride_bytes};
    out->timestamp_us = delivered_ * period_us_;
    out->sequence = static_cast<std::uint32_t>(delivered_);
    out->source_id = delivered_ + 1;
    out->capture_index = delivered_;
    out->label = -1;
    ++delivered_;
    return hal::CameraStatus::kOk;
  }
  int delivered() const { return delivered_; }

 private:
  int w_, h_;
  std::int64_t period_us_;
  std::vector<std::vector<std::uint8_t>> frames_;
  int delivered_ = 0;
  int limit_ = -1;
};

}  // namespace loom::test
