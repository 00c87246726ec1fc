// The size-expansion detector's frame counts are times
// (docs/size-expansion-detector.md, "Frame counts are times"): on a rendered
// head-on approach (seed 000, section 3; exact truth) with frames removed,
//  - the pair across the gap is measured over its real interval, so its
//    time to contact is the true one;
//  - the hold of release_frames runs out in time, and the hysteresis counts
//    only frames that were seen: a gap neither raises nor keeps the flag.
#include <doctest/doctest.h>

#include <memory>
#include <vector>

#include "algo/expansion/expansion_detector.hpp"
#include "host_sim/render/approach_scene.hpp"
#include "tests/support/scene_runner.hpp"

namespace {

struct Step {
  int frame = 0;  // N (1-based)
  double true_ttc_s = -1;
  loom::ExpansionResult result;
};

// Renders every frame of `spec` and gives the detector those for which
// keep(N) is true, at their own times (N - 1) / fps.
template <typename Keep>
std::vector<Step> run_with_gaps(const loom::host::ApproachSpec& spec, const loom::ExpansionDetectorConfig& config, Keep keep) {
  std::vector<Step> out;
  loom::host::ApproachScene scene;
  std::string error;
  REQUIRE_MESSAGE(scene.init(spec, &error), error);
  const int w = spec.width_px, h = spec.height_px;
  std::vector<std::byte> memory(loom::ExpansionDetector::arena_bytes_needed(config, w, h));
  loom::ByteArena arena(memory.data(), memory.size());
  auto detector = std::make_unique<loom::ExpansionDetector>();
  REQUIRE(detector->init(config, w, h, &arena));
  std::vector<std::uint8_t> pixels(std::size_t(w) * std::size_t(h));
  const loom::MutableGreyImage image{pixels.data(), w, h, w};
  for (int i = 0; i < scene.frame_count(); ++i) {
    loom::host::FrameTruth truth;
    REQUIRE(scene.render(i, image, &truth));
    if (!keep(truth.frame)) continue;
    Step s;
    s.frame = truth.frame;
    s.true_ttc_s = truth.ttc_s;
    s.result = detector->process(image.view(), truth.t_s, truth.frame);
    out.push_back(s);
  }
  return out;
}

loom::host::ApproachSpec approach() {
  loom::host::ApproachSpec spec;
  spec.width_px = 320;
  spec.height_px = 240;
  spec.speed_mps = 2.0;
  spec.start_distance_m = 4.0;
  spec.end_distance_m = 0.5;
  spec.texture_name = "graf1";
  spec.textures_dir = loom::test::textures_dir();
  return spec;
}

}  // namespace

TEST_CASE("gap: a pair across removed frames is measured over its real interval, with the true time to contact") {
  const loom::host::ApproachSpec spec = approach();
  loom::ExpansionDetectorConfig config;  // the defaults, 30 Hz nominal
  const int first_lost = 20, last_lost = 31;  // 12 frames lost
  const auto run = run_with_gaps(spec, config, [&](int n) { return n < first_lost || n > last_lost; });
  bool found = false;
  for (const Step& s : run) {
    if (s.frame != last_lost + 1) continue;
    found = true;
    REQUIRE(s.result.skip == loom::ExpansionSkip::kNone);
    CHECK(s.result.reference_frame_index == first_lost - 1);
    CHECK(s.result.interval_s == doctest::Approx((last_lost - first_lost + 2) / spec.fps).epsilon(1e-6));
    MESSAGE("frame " << s.frame << ": dt " << s.result.interval_s << " s, TTC " << s.result.ttc_s << " s, true "
                     << s.true_ttc_s << " s");
    CHECK(s.result.ttc_s == doctest::Approx(s.true_ttc_s).epsilon(0.15));
  }
  CHECK(found);
  // The rungs after the gap: the previous frame (one period), then the frame
  // before the gap; never a shorter interval than the real one.
  for (const Step& s : run)
    if (s.result.skip == loom::ExpansionSkip::kNone)
      CHECK(s.result.interval_s >= (s.frame - s.result.reference_frame_index) / spec.fps - 1e-6);
}

TEST_CASE("gap: the hold runs out in time and a gap confirms nothing: the flag after a long gap needs new states") {
  const loom::host::ApproachSpec spec = approach();
  loom::ExpansionDetectorConfig config;
  // Without the gap: the first frame the flag is up.
  const auto full = run_with_gaps(spec, config, [](int) { return true; });
  int first_flag = -1;
  for (const Step& s : full)
    if (s.result.obstacle && first_flag < 0) first_flag = s.frame;
  REQUIRE(first_flag > 0);
  // Lose the frames right after it, longer than the hold (release_frames
  // periods) and the hysteresis window.
  const int lost = config.release_frames + config.confirm_window_frames + 4;
  const auto gapped =
      run_with_gaps(spec, config, [&](int n) { return n <= first_flag || n > first_flag + lost; });
  const Step* before = nullptr;
  const Step* after = nullptr;
  for (std::size_t i = 0; i + 1 < gapped.size(); ++i)
    if (gapped[i].frame == first_flag) {
      before = &gapped[i];
      after = &gapped[i + 1];
    }
  REQUIRE(before != nullptr);
  CHECK(before->result.obstacle);
  REQUIRE(after->frame == first_flag + lost + 1);
  // Counted in frames, the frame after the gap would be one frame into the hold;
  // in time the hold has run out, and one seen state cannot confirm (2 of 3).
  CHECK_FALSE(after->result.held);
  CHECK_FALSE(after->result.obstacle);
}
