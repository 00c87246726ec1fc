// The frames the policies of an encounter share (host_sim/flight/frame_cache.hpp):
// a frame found in the cache is byte for byte the frame a render of that
// tick and pose makes; any difference in what the render reads (the pose
// by one ulp, the velocity, the tick and its noise seed) is a miss and a
// render of its own; a full cache still renders, it only stops keeping.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "host_sim/flight/encounter.hpp"
#include "host_sim/flight/flight_world.hpp"
#include "host_sim/flight/frame_cache.hpp"

namespace {

using loom::MutableGreyImage;
using namespace loom::host;

struct Image {
  std::vector<std::uint8_t> pixels;
  MutableGreyImage view;
  Image(int width_px, int height_px)
      : pixels(std::size_t(width_px) * std::size_t(height_px)), view{pixels.data(), width_px, height_px, width_px} {}
};

// Encounter 0 of seed 1 (procedural textures), its renderer, and the
// vehicle a little way along the mission, moving and tilted.
struct Setup {
  EncounterSpec spec;
  Encounter encounter = make_encounter(spec, 1, 0);
  WorldRenderer renderer;
  QuadrotorState state;
  Setup() {
    std::string error;
    REQUIRE(renderer.init(encounter.scenario.world, spec.width_px, spec.height_px,
                          encounter.scenario.camera.fov_diag_deg, &error));
    state = initial_state(encounter.scenario);
    state.position_ned_m[0] = 4.25;
    state.velocity_ned_mps[0] = 2.5;
    state.pitch_rad = -0.05;
  }
  // render_view's frame, the reference every reused frame must equal.
  std::vector<std::uint8_t> rendered(const QuadrotorState& s, double t_s, std::uint64_t seed) {
    Image image(spec.width_px, spec.height_px);
    render_view(renderer, encounter.scenario.world, s, t_s, seed, image.view);
    return image.pixels;
  }
  std::vector<std::uint8_t> through(FrameCache* cache, const QuadrotorState& s, int tick, double t_s,
                                    std::uint64_t seed) {
    Image image(spec.width_px, spec.height_px);
    render_or_reuse(cache, renderer, encounter.scenario.world, s, tick, t_s, seed, image.view);
    return image.pixels;
  }
};

}  // namespace

TEST_CASE("frame cache: a hit returns the frame a render of the same tick and pose makes") {
  Setup setup;
  FrameCache cache;
  const std::vector<std::uint8_t> reference = setup.rendered(setup.state, 1.7, 77);
  CHECK(setup.through(&cache, setup.state, 25, 1.7, 77) == reference);  // rendered, kept
  CHECK(cache.misses() == 1);
  CHECK(cache.hits() == 0);
  CHECK(cache.bytes() == reference.size());
  CHECK(setup.through(&cache, setup.state, 25, 1.7, 77) == reference);  // reused
  CHECK(cache.hits() == 1);
  CHECK(cache.bytes() == reference.size());
  CHECK(setup.through(nullptr, setup.state, 25, 1.7, 77) == reference);  // no cache: rendered
}

TEST_CASE("frame cache: whatever the render reads differs, the frame is rendered, not reused") {
  Setup setup;
  FrameCache cache;
  setup.through(&cache, setup.state, 25, 1.7, 77);
  QuadrotorState moved = setup.state;
  moved.position_ned_m[1] = std::nextafter(moved.position_ned_m[1], 1.0);  // one ulp to the right
  QuadrotorState turned = setup.state;
  turned.yaw_rad = 0.01;
  QuadrotorState faster = setup.state;
  faster.velocity_ned_mps[2] = 0.5;  // a blurred exposure would end elsewhere
  CHECK(setup.through(&cache, moved, 25, 1.7, 77) == setup.rendered(moved, 1.7, 77));
  CHECK(setup.through(&cache, turned, 25, 1.7, 77) == setup.rendered(turned, 1.7, 77));
  CHECK(setup.through(&cache, faster, 25, 1.7, 77) == setup.rendered(faster, 1.7, 77));
  CHECK(setup.through(&cache, setup.state, 26, 1.7, 77) == setup.rendered(setup.state, 1.7, 77));
  CHECK(setup.through(&cache, setup.state, 25, 1.7, 78) == setup.rendered(setup.state, 1.7, 78));
  CHECK(cache.hits() == 0);
  CHECK(cache.misses() == 6);
  // Each of them is held now, beside the first.
  CHECK(setup.through(&cache, moved, 25, 1.7, 77) == setup.rendered(moved, 1.7, 77));
  CHECK(cache.hits() == 1);
}

TEST_CASE("frame cache: a full cache renders every frame and keeps no more") {
  Setup setup;
  const std::size_t frame_bytes = std::size_t(setup.spec.width_px) * std::size_t(setup.spec.height_px);
  FrameCache cache(frame_bytes);  // room for one frame
  setup.through(&cache, setup.state, 1, 0.1, 1);
  QuadrotorState later = setup.state;
  later.position_ned_m[0] += 0.2;
  CHECK(setup.through(&cache, later, 2, 0.2, 2) == setup.rendered(later, 0.2, 2));
  CHECK(cache.bytes() == frame_bytes);
  CHECK(setup.through(&cache, later, 2, 0.2, 2) == setup.rendered(later, 0.2, 2));  // not kept: rendered again
  CHECK(cache.hits() == 0);
  CHECK(setup.through(&cache, setup.state, 1, 0.1, 1) == setup.rendered(setup.state, 0.1, 1));
  CHECK(cache.hits() == 1);
}
