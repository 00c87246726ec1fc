// Rendered frames shared by the flights of one world: the four policies of
// an encounter fly the same world from the same start and fly the same
// poses until their setpoints first differ, so each frame up to then is
// rendered once and reused (docs/closed-loop.md, "Encounters").
//
// A frame is reused only when everything the render reads is the same,
// bit for bit: the tick, its time, the frame's noise seed and the
// vehicle's pose and velocity (render_view: the pose, and the velocity for
// the end of a blurred exposure). The renderer is deterministic (same
// inputs, same bytes; world_renderer.hpp), so a reused frame is the frame
// a render would have made: the flights' results do not change. The world
// itself is not part of the key: one cache serves the flights of one world
// (the caller's side of the contract).
//
// Host tool (std::vector); memory bounded by max_bytes: once full, new
// frames are rendered and not kept. Not thread-safe: one per worker.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/image_view.hpp"
#include "host_sim/flight/quadrotor_model.hpp"
#include "host_sim/render/world_renderer.hpp"

namespace loom::host {

// What render_view reads from a flight's tick: the camera's pose and the
// velocity that ends a blurred exposure.
struct FrameKey {
  int tick = 0;
  double t_s = 0.0;
  std::uint64_t frame_seed = 0;
  CameraPose pose;
  WorldVec velocity_ned_mps;
};
FrameKey frame_key(int tick, double t_s, std::uint64_t frame_seed, const QuadrotorState& s);

class FrameCache {
 public:
  // 128 MB: every frame of three flights of the longest encounter (its
  // 35.6 s timeout at 15 Hz, 320x240: 3 x 534 x 77 kB = 123 MB), so the
  // fourth policy finds whatever the first three flew.
  static constexpr std::size_t kDefaultMaxBytes = std::size_t(128) << 20;
  explicit FrameCache(std::size_t max_bytes = kDefaultMaxBytes) : max_bytes_(max_bytes) {}

  // Copies the frame held for `key` into `out` (same size); false when none is.
  bool find(const FrameKey& key, const MutableGreyImage& out);
  // Keeps `frame` for `key` unless one is held already or the cache is full.
  void keep(const FrameKey& key, const GreyImageView& frame);

  std::size_t hits() const { return hits_; }
  std::size_t misses() const { return misses_; }
  std::size_t bytes() const { return bytes_; }

 private:
  struct Entry {
    FrameKey key;
    int width_px = 0, height_px = 0;
    std::vector<std::uint8_t> pixels;  // rows packed
  };
  const Entry* lookup(const FrameKey& key, int width_px, int height_px) const;

  std::size_t max_bytes_;
  std::size_t bytes_ = 0;
  std::size_t hits_ = 0, misses_ = 0;
  std::vector<std::vector<Entry>> by_tick_;  // entries of tick i at [i]
};

// The tick's view (render_view's): the cache's frame for it when it holds
// one, else rendered and kept. cache == nullptr: rendered.
void render_or_reuse(FrameCache* cache, const WorldRenderer& renderer, const World& world, const QuadrotorState& s,
                     int tick, double t_s, std::uint64_t frame_seed, const MutableGreyImage& out);

}  // namespace loom::host
