// Requirements on bad input to the detector: a frame of the wrong size, with
// no pixels or with a non-finite time is refused and counted and changes
// nothing (an obstacle being flagged stays flagged: the safe side); frames
// of pure noise never raise the flag.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "algo/expansion/expansion_detector.hpp"
#include "host_sim/render/approach_scene.hpp"
#include "tests/support/scene_runner.hpp"

using namespace loom;

TEST_CASE("refused frames are counted and leave the obstacle flag as it was") {
  host::ApproachSpec spec;
  spec.width_px = 320;
  spec.height_px = 240;
  spec.textures_dir = test::textures_dir();
  host::ApproachScene scene;
  REQUIRE(scene.init(spec, nullptr));
  ExpansionDetectorConfig config;
  std::vector<std::byte> memory(ExpansionDetector::arena_bytes_needed(config, 320, 240));
  ByteArena arena(memory.data(), memory.size());
  auto detector = std::make_unique<ExpansionDetector>();
  REQUIRE(detector->init(config, 320, 240, &arena));
  std::vector<std::uint8_t> pixels(320 * 240);
  const MutableGreyImage image{pixels.data(), 320, 240, 320};
  bool flagged = false;
  int i = 0;
  for (; i < scene.frame_count() && !flagged; ++i) {
    host::FrameTruth truth;
    REQUIRE(scene.render(i, image, &truth));
    flagged = detector->process(image.view(), truth.t_s, truth.frame).obstacle;
  }
  REQUIRE(flagged);
  // Wrong size, no pixels, NaN time: each refused, counted, flag kept.
  const GreyImageView wrong_size{pixels.data(), 160, 120, 160};
  CHECK(detector->process(wrong_size, 10.0, 1000).skip == ExpansionSkip::kBadFrame);
  CHECK(detector->last().obstacle);
  CHECK(detector->process(GreyImageView{}, 10.1, 1001).obstacle);
  CHECK(detector->process(image.view(), std::nan(""), 1002).obstacle);
  CHECK(detector->bad_frames() == 3);
}

TEST_CASE("frames of random noise never raise the obstacle flag") {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> grey(0, 255);
  ExpansionDetectorConfig config;
  std::vector<std::byte> memory(ExpansionDetector::arena_bytes_needed(config, 324, 244));
  ByteArena arena(memory.data(), memory.size());
  auto detector = std::make_unique<ExpansionDetector>();
  REQUIRE(detector->init(config, 324, 244, &arena));
  std::vector<std::uint8_t> pixels(324 * 244);
  int flags = 0;
  for (int f = 0; f < 40; ++f) {
    for (auto& p : pixels) p = static_cast<std::uint8_t>(grey(rng));
    flags += detector->process(GreyImageView{pixels.data(), 324, 244, 324}, f / 30.0, f + 1).obstacle ? 1 : 0;
  }
  CHECK(flags == 0);
}
