// See frame_cache.hpp.
#include "host_sim/flight/frame_cache.hpp"

#include <cstring>
#include <utility>

#include "host_sim/flight/flight_world.hpp"

namespace loom::host {
namespace {

// Bit for bit: -0.0 and 0.0 (or two NaNs) are not assumed to render alike.
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same(const WorldVec& a, const WorldVec& b) { return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z); }

bool same(const FrameKey& a, const FrameKey& b) {
  return a.tick == b.tick && a.frame_seed == b.frame_seed && same(a.t_s, b.t_s) &&
         same(a.pose.position_ned_m, b.pose.position_ned_m) && same(a.pose.roll_rad, b.pose.roll_rad) &&
         same(a.pose.pitch_rad, b.pose.pitch_rad) && same(a.pose.yaw_rad, b.pose.yaw_rad) &&
         same(a.velocity_ned_mps, b.velocity_ned_mps);
}

}  // namespace

FrameKey frame_key(int tick, double t_s, std::uint64_t frame_seed, const QuadrotorState& s) {
  FrameKey key;
  key.tick = tick;
  key.t_s = t_s;
  key.frame_seed = frame_seed;
  key.pose = camera_pose(s);
  key.velocity_ned_mps = WorldVec{s.velocity_ned_mps[0], s.velocity_ned_mps[1], s.velocity_ned_mps[2]};
  return key;
}

const FrameCache::Entry* FrameCache::lookup(const FrameKey& key, int width_px, int height_px) const {
  if (key.tick < 0 || std::size_t(key.tick) >= by_tick_.size()) return nullptr;
  for (const Entry& e : by_tick_[std::size_t(key.tick)])
    if (e.width_px == width_px && e.height_px == height_px && same(e.key, key)) return &e;
  return nullptr;
}

bool FrameCache::find(const FrameKey& key, const MutableGreyImage& out) {
  const Entry* e = lookup(key, out.width_px, out.height_px);
  if (e == nullptr) {
    ++misses_;
    return false;
  }
  ++hits_;
  const std::size_t width = std::size_t(e->width_px);
  for (int y = 0; y < e->height_px; ++y) std::memcpy(out.row(y), e->pixels.data() + std::size_t(y) * width, width);
  return true;
}

void FrameCache::keep(const FrameKey& key, const GreyImageView& frame) {
  const std::size_t width = std::size_t(frame.width_px), size = width * std::size_t(frame.height_px);
  if (key.tick < 0 || bytes_ + size > max_bytes_ || lookup(key, frame.width_px, frame.height_px) != nullptr) return;
  if (std::size_t(key.tick) >= by_tick_.size()) by_tick_.resize(std::size_t(key.tick) + 1);
  Entry e;
  e.key = key;
  e.width_px = frame.width_px;
  e.height_px = frame.height_px;
  e.pixels.resize(size);
  for (int y = 0; y < frame.height_px; ++y) std::memcpy(e.pixels.data() + std::size_t(y) * width, frame.row(y), width);
  by_tick_[std::size_t(key.tick)].push_back(std::move(e));
  bytes_ += size;
}

void render_or_reuse(FrameCache* cache, const WorldRenderer& renderer, const World& world, const QuadrotorState& s,
                     int tick, double t_s, std::uint64_t frame_seed, const MutableGreyImage& out) {
  if (cache == nullptr) {
    render_view(renderer, world, s, t_s, frame_seed, out);
    return;
  }
  const FrameKey key = frame_key(tick, t_s, frame_seed, s);
  if (cache->find(key, out)) return;
  render_view(renderer, world, s, t_s, frame_seed, out);
  cache->keep(key, out.view());
}

}  // namespace loom::host
