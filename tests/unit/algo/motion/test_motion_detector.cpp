// The moving-object detector of seed 001, section III.1
// (algo/motion/motion_detector.hpp): points whose motion differs from the
// background homography are kept and clustered into boxes; a textured
// background moved by the camera gives nothing, a patch moving on its own
// gives a box; failures are reported, never crashes.
#include <doctest/doctest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "algo/motion/motion_detector.hpp"
#include "core/math_constants.hpp"

#include "tests/support/owned_image.hpp"

using namespace loom;

namespace {

using Image = loom::test::OwnedImage;

// A detector with its arena, as start-up code would make it.
struct Fixture {
  std::vector<std::byte> memory;
  ByteArena arena;
  std::unique_ptr<MotionDetector> detector = std::make_unique<MotionDetector>();
  MotionDetections detections;
  MotionDiagnostics diagnostics;

  Fixture(int w, int h, const MotionDetectorConfig& config = MotionDetectorConfig{}) {
    cv::setNumThreads(0);
    memory.resize(MotionDetector::arena_bytes_needed(config, w, h));
    REQUIRE(!memory.empty());
    arena = ByteArena(memory.data(), memory.size());
    REQUIRE(detector->init(config, w, h, &arena));
    arena.seal();
  }
  MotionFrameStatus step(const Image& frame, double t_s) {
    return detector->process(frame.view(), t_s, &detections, &diagnostics);
  }
};

// Smooth background with saddles and blobs (corners for Shi-Tomasi),
// periods of 17 px and more so that bilinear resampling is accurate.
double background(double X, double Y) {
  const double k = 2.0 * loom::kPi;
  return 120.0 + 45.0 * std::sin(k * X / 31.0 + 0.3) * std::sin(k * Y / 23.0) + 35.0 * std::sin(k * (X + 0.7 * Y) / 17.0) +
         20.0 * std::cos(k * (X - Y) / 41.0);
}

constexpr int kPatch_px = 16;

// Frame k of a camera translating by (1.3, 0.6) px a frame over the
// background, with a checker patch moving on its own (patch_x, patch_y is
// its top-left corner in the frame) unless patch_x < 0.
Image render(int w, int h, int k, double patch_x, double patch_y, int patch_px = kPatch_px) {
  Image image(w, h);
  const double ox = 1.3 * k, oy = 0.6 * k;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double v = background(x + ox, y + oy);
      const double u = x - patch_x, t = y - patch_y;
      const int square = patch_px / 4;
      if (patch_x >= 0 && u >= 0 && t >= 0 && u < patch_px && t < patch_px)
        v = ((static_cast<int>(u) / square + static_cast<int>(t) / square) % 2 == 0) ? 235.0 : 20.0;
      image.at(x, y) = static_cast<std::uint8_t>(std::lround(std::fmin(255.0, std::fmax(0.0, v))));
    }
  return image;
}

bool contains(const MotionDetection& d, double x, double y) {
  return x >= d.x_px && x <= d.x_px + d.w_px && y >= d.y_px && y <= d.y_px + d.h_px;
}

}  // namespace

TEST_CASE("points moving against a background homography are pruned into one box at the moving cluster") {
  Fixture f(320, 240);
  // Background: a small rotation, zoom and shift; 200 points on a grid follow it.
  Homography g;
  const double a = 0.01, s = 1.01;
  g.h[0] = s * std::cos(a); g.h[1] = -s * std::sin(a); g.h[2] = 2.0;
  g.h[3] = s * std::sin(a); g.h[4] = s * std::cos(a); g.h[5] = -1.0;
  std::vector<Point2f> from, to;
  for (int y = 10; y < 240; y += 17)
    for (int x = 10; x < 320; x += 23) {
      from.push_back(Point2f{static_cast<float>(x), static_cast<float>(y)});
      to.push_back(apply_homography(g, from.back()));
    }
  const std::size_t background_points = from.size();
  // A 5 x 5 cluster of points 2 px apart at (200, 100) that moves 3 px right
  // and 1 px down more than the background does there.
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) {
      const Point2f p{200.0f + 2.0f * i, 100.0f + 2.0f * j};
      const Point2f q = apply_homography(g, p);
      from.push_back(p);
      to.push_back(Point2f{q.x + 3.0f, q.y + 1.0f});
    }
  MotionDetections out;
  MotionDiagnostics diag;
  const double dt_s = 1.0 / 30.0;
  const int n = f.detector->prune_and_cluster(Span<const Point2f>(from.data(), from.size()),
                                              Span<const Point2f>(to.data(), to.size()), g, dt_s, &out, &diag);
  CHECK(diag.moving_points == 25);  // no background point survives the pruning
  REQUIRE(n == 1);
  const MotionDetection& d = out[0];
  CHECK(d.point_count == 25);
  // The box is the cluster's extent carried to F_t (+3, +1 and the background's motion).
  const Point2f centre_t = apply_homography(g, Point2f{204.0f, 104.0f});
  CHECK(d.x_px + d.w_px / 2 == doctest::Approx(centre_t.x + 3.0).epsilon(0.01));
  CHECK(d.y_px + d.h_px / 2 == doctest::Approx(centre_t.y + 1.0).epsilon(0.01));
  CHECK(d.w_px == doctest::Approx(9.0f).epsilon(0.05));
  // Velocity: the residual motion (3, 1) px a frame in px/s.
  CHECK(d.vx_pxps == doctest::Approx(3.0 / dt_s).epsilon(0.01));
  CHECK(d.vy_pxps == doctest::Approx(1.0 / dt_s).epsilon(0.01));
  CHECK(d.score > 1.0f);
  CHECK(background_points > 100);
}

TEST_CASE("motion below the pruning threshold and clusters smaller than the minimum give no box") {
  MotionDetectorConfig config;
  Fixture f(320, 240, config);
  const Homography g;  // a still camera
  std::vector<Point2f> from, to;
  const float below = 0.8f * static_cast<float>(std::sqrt(config.motion_difference_threshold_px2));
  for (int i = 0; i < 10; ++i) {  // a slow cluster: under sqrt(T) a frame
    from.push_back(Point2f{50.0f + i, 50.0f});
    to.push_back(Point2f{50.0f + i + below, 50.0f});
  }
  for (int i = 0; i < config.min_cluster_points - 1; ++i) {  // a fast pair: too few points
    from.push_back(Point2f{250.0f + i, 200.0f});
    to.push_back(Point2f{255.0f + i, 200.0f});
  }
  MotionDetections out;
  CHECK(f.detector->prune_and_cluster(Span<const Point2f>(from.data(), from.size()),
                                      Span<const Point2f>(to.data(), to.size()), g, 1.0 / 30.0, &out) == 0);
  CHECK(out.empty());
}

TEST_CASE("a patch moving over a translating textured background is detected there and nowhere else") {
  // At 192 x 144 everything runs on the input; at 384 x 288 on pyramid
  // level 1 (processing_max_width_px), and the boxes come back in input pixels.
  int kW = 192, kH = 144, level = 0;
  SUBCASE("at the input's resolution") {}
  SUBCASE("on a reduced pyramid level") {
    kW = 384;
    kH = 288;
    level = 1;
  }
  Fixture f(kW, kH);
  CHECK(f.detector->processing_level() == level);
  int detected_frames = 0, ok_frames = 0, elsewhere = 0;
  for (int k = 0; k < 10; ++k) {
    const int scale = 1 << level, patch = kPatch_px * scale;  // the same scene, finer sampled
    const double px = (40.0 + 3.0 * k) * scale, py = (50.0 + 1.5 * k) * scale;  // 3 px/frame against the background
    const MotionFrameStatus status = f.step(render(kW, kH, k, px, py, patch), k / 30.0);
    if (k < 2) {
      CHECK(status == MotionFrameStatus::kWarmingUp);
      continue;
    }
    REQUIRE_MESSAGE(status == MotionFrameStatus::kOk, to_string(status));
    ++ok_frames;
    CHECK(f.diagnostics.inliers >= 20);
    const double cx = px + patch / 2.0, cy = py + patch / 2.0;
    bool found = false;
    for (const MotionDetection& d : f.detections) {
      if (contains(d, cx, cy))
        found = true;
      else
        ++elsewhere;
    }
    detected_frames += found;
  }
  CHECK(ok_frames == 8);
  CHECK(detected_frames >= 7);
  CHECK(elsewhere == 0);
  CHECK(f.detector->pyramid_reallocations() == 0);
}

TEST_CASE("a line of moving points thinner than one candidate cell gives no box; a 2-D cluster does") {
  MotionDetectorConfig config;
  Fixture f(320, 240, config);
  const Homography g;  // a still camera
  std::vector<Point2f> from, to;
  for (int i = 0; i < 8; ++i) {  // 8 points on one row, 2 px apart, 3 px a frame: an edge's residue
    from.push_back(Point2f{40.0f + 2.0f * i, 60.0f});
    to.push_back(Point2f{43.0f + 2.0f * i, 60.0f});
  }
  MotionDetections out;
  MotionDiagnostics diag;
  CHECK(f.detector->prune_and_cluster(Span<const Point2f>(from.data(), from.size()),
                                      Span<const Point2f>(to.data(), to.size()), g, 1.0 / 30.0, &out, &diag) == 0);
  CHECK(diag.clusters_thin == 1);
  from.clear();
  to.clear();
  for (int i = 0; i < 9; ++i) {  // a 3 x 3 block of points 2 px apart (5 px square), the same motion
    from.push_back(Point2f{40.0f + 2.0f * static_cast<float>(i % 3), 60.0f + 2.0f * static_cast<float>(i / 3)});
    to.push_back(Point2f{from.back().x + 3.0f, from.back().y});
  }
  CHECK(f.detector->prune_and_cluster(Span<const Point2f>(from.data(), from.size()),
                                      Span<const Point2f>(to.data(), to.size()), g, 1.0 / 30.0, &out, &diag) == 1);
  CHECK(diag.clusters_thin == 0);
}

TEST_CASE("the changed share of B under a box is high on the moving patch, low elsewhere, -1 without a B") {
  constexpr int kW = 192, kH = 144;
  Fixture f(kW, kH);
  const BoundingBox anywhere{10, 10, 40, 40};
  CHECK(f.detector->changed_fraction(anywhere) == -1.0);  // nothing processed yet
  double on_patch = 0, off_patch = 1;
  for (int k = 0; k < 6; ++k) {
    const double px = 40.0 + 3.0 * k, py = 50.0 + 1.5 * k;
    const MotionFrameStatus status = f.step(render(kW, kH, k, px, py), k / 30.0);
    if (k < 2) {
      CHECK(f.detector->changed_fraction(anywhere) == -1.0);  // warming up: no B this frame
      continue;
    }
    REQUIRE(status == MotionFrameStatus::kOk);
    const BoundingBox patch{static_cast<float>(px), static_cast<float>(py), static_cast<float>(px + kPatch_px),
                            static_cast<float>(py + kPatch_px)};
    on_patch = f.detector->changed_fraction(patch);
    off_patch = f.detector->changed_fraction(BoundingBox{130, 90, 130 + kPatch_px, 90 + kPatch_px});
  }
  CHECK(on_patch > 0.3);
  CHECK(off_patch < 0.05);
  CHECK(f.detector->changed_fraction(BoundingBox{-50, -50, -10, -10}) == 0.0);  // outside the image
}

TEST_CASE("a textured background moved by the camera alone gives no detection") {
  constexpr int kW = 192, kH = 144;
  Fixture f(kW, kH);
  int detections = 0;
  for (int k = 0; k < 8; ++k) {
    const MotionFrameStatus status = f.step(render(kW, kH, k, -1, -1), k / 30.0);
    if (k >= 2) CHECK(status == MotionFrameStatus::kOk);
    detections += static_cast<int>(f.detections.size());
  }
  CHECK(detections == 0);
}

TEST_CASE("a blank image reports a failed background fit and gives no detections") {
  Fixture f(160, 120);
  const Image blank(160, 120, 128);
  for (int k = 0; k < 4; ++k) {
    const MotionFrameStatus status = f.step(blank, k / 30.0);
    CHECK(f.detections.empty());
    CHECK(f.diagnostics.status == status);
    if (k == 0) CHECK(status == MotionFrameStatus::kWarmingUp);
    if (k > 0) {
      CHECK(status == MotionFrameStatus::kTooFewCorners);
      CHECK(f.diagnostics.corners < f.detector->config().fit.min_inliers);
    }
  }
  // After textured frames return, a frame whose G_{t-1} failed says so.
  CHECK(f.step(render(160, 120, 0, -1, -1), 4 / 30.0) == MotionFrameStatus::kTooFewCorners);
  CHECK(f.step(render(160, 120, 1, -1, -1), 5 / 30.0) == MotionFrameStatus::kPreviousFitFailed);
  CHECK(f.step(render(160, 120, 2, -1, -1), 6 / 30.0) == MotionFrameStatus::kOk);
}

TEST_CASE("bad input is refused with a status: wrong size, null view, non-increasing time, no init") {
  Fixture f(160, 120);
  const Image good = render(160, 120, 0, -1, -1);
  const Image small(80, 60, 100);
  CHECK(f.step(small, 0.0) == MotionFrameStatus::kBadFrame);
  CHECK(f.detector->process(GreyImageView{}, 0.0, &f.detections) == MotionFrameStatus::kBadFrame);
  CHECK(f.step(good, 1.0) == MotionFrameStatus::kWarmingUp);
  CHECK(f.step(good, 1.0) == MotionFrameStatus::kBadTimestamp);
  CHECK(f.step(good, std::nan("")) == MotionFrameStatus::kBadTimestamp);
  CHECK(f.detections.empty());

  MotionDetector uninitialised;
  MotionDetections out;
  CHECK(uninitialised.process(good.view(), 0.0, &out) == MotionFrameStatus::kNotInitialised);

  // Sizing: unusable sizes and configs need no arena and do not initialise.
  MotionDetectorConfig bad;
  bad.b_threshold = 0;
  CHECK(MotionDetector::arena_bytes_needed(bad, 160, 120) == 0);
  CHECK(MotionDetector::arena_bytes_needed(MotionDetectorConfig{}, 8, 8) == 0);
  CHECK(MotionDetector::arena_bytes_needed(MotionDetectorConfig{}, cap::kMaxImageWidth_px + 1, 100) == 0);
  std::vector<std::byte> too_little(MotionDetector::arena_bytes_needed(MotionDetectorConfig{}, 160, 120) / 2);
  ByteArena arena(too_little.data(), too_little.size());
  auto detector = std::make_unique<MotionDetector>();
  CHECK_FALSE(detector->init(MotionDetectorConfig{}, 160, 120, &arena));
  CHECK_FALSE(detector->initialised());
}

TEST_CASE("an even LK window is made odd, and the arena sized for that config is enough for it") {
  for (int window : {14, 16}) {
    MotionDetectorConfig even;
    even.lk_window_px = window;
    even.moving_lk_window_px = window;
    for (const int w : {320, 640}) {
      const int h = w * 3 / 4;
      std::vector<std::byte> memory(MotionDetector::arena_bytes_needed(even, w, h));
      REQUIRE(!memory.empty());
      ByteArena arena(memory.data(), memory.size());
      auto detector = std::make_unique<MotionDetector>();
      CHECK_MESSAGE(detector->init(even, w, h, &arena), "window ", window, " at ", w, "x", h);
      CHECK(detector->config().lk_window_px == window + 1);
    }
  }
}

namespace {
// The background alone seen by a camera at offset (ox, oy) px.
Image render_background_at(int w, int h, double ox, double oy) {
  Image image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      image.at(x, y) = static_cast<std::uint8_t>(std::lround(std::fmin(255.0, std::fmax(0.0, background(x + ox, y + oy)))));
  return image;
}
}  // namespace

TEST_CASE("predicted LK starts: a steady camera motion needs no full search; a jerk falls back to it, counted, with the seed's result") {
  constexpr int kW = 192, kH = 144;
  REQUIRE(MotionDetectorConfig{}.lk_predicted_max_level >= 0);
  MotionDetectorConfig seed_search;
  seed_search.lk_predicted_max_level = -1;
  Fixture f(kW, kH), g(kW, kH, seed_search);
  // Steady 2 px a frame: G_{t-1} predicts every frame to within LK's precision.
  double ox = 0.0;
  for (int k = 0; k < 6; ++k, ox += 2.0) {
    const Image frame = render_background_at(kW, kH, ox, 0.0);
    const MotionFrameStatus status = f.step(frame, k / 30.0);
    g.step(frame, k / 30.0);
    if (k >= 2) {
      CHECK(status == MotionFrameStatus::kOk);
      CHECK(f.diagnostics.inliers * 10 >= f.diagnostics.corners * 8);  // most corners on the background
      CHECK(f.detections.empty());
    }
  }
  CHECK(f.detector->prediction_fallbacks() == 0);
  // A jerk: the view moves 26 px in one frame after 2 px a frame; the
  // prediction is 24 px off, beyond one level of a 15 px window.
  const Image jerk = render_background_at(kW, kH, ox + 24.0, 0.0);
  const MotionFrameStatus predicted = f.step(jerk, 6 / 30.0);
  const MotionFrameStatus full = g.step(jerk, 6 / 30.0);
  CHECK(f.detector->prediction_fallbacks() == 1);
  CHECK(g.detector->prediction_fallbacks() == 0);
  // After the fallback the frame is the seed's search: the same status, fit and boxes.
  CHECK(predicted == full);
  CHECK(f.diagnostics.tracked == g.diagnostics.tracked);
  CHECK(f.diagnostics.inliers == g.diagnostics.inliers);
  CHECK(f.detections.size() == g.detections.size());
}

TEST_CASE("the noise-scaled pruning threshold: a patch moving 3 px a frame is kept at the fixed T and dropped when T is raised far above it") {
  constexpr int kW = 192, kH = 144;
  MotionDetectorConfig scaled;
  scaled.difference_noise_sigmas = 1e4;  // T_frame = (1e4 x rms)^2: far above the patch's 3 px a frame
  Fixture fixed(kW, kH), noisy(kW, kH, scaled);
  int fixed_boxes = 0, scaled_boxes = 0;
  for (int k = 0; k < 8; ++k) {
    const Image frame = render(kW, kH, k, 40.0 + 3.0 * k, 50.0 + 1.5 * k);
    fixed.step(frame, k / 30.0);
    noisy.step(frame, k / 30.0);
    if (k < 2) continue;
    REQUIRE(noisy.diagnostics.fit_rms_px > 0.0);  // the scale exists: the fit has a residual
    fixed_boxes += static_cast<int>(fixed.detections.size());
    scaled_boxes += static_cast<int>(noisy.detections.size());
  }
  CHECK(fixed_boxes >= 5);
  CHECK(scaled_boxes == 0);
}

namespace {

// Frame k of the translating background with two checker patches moving on
// their own: a large one (40 px, 3 px a frame right) and a small one
// (12 px, 3 px a frame down), far apart.
Image render_two_patches(int w, int h, int k) {
  Image image = render(w, h, k, 20.0 + 3.0 * k, 30.0, 40);
  const double sx = 150.0, sy = 20.0 + 3.0 * k;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double u = x - sx, t = y - sy;
      if (u >= 0 && t >= 0 && u < 12 && t < 12)
        image.at(x, y) = ((static_cast<int>(u) / 3 + static_cast<int>(t) / 3) % 2 == 0) ? 235 : 20;
    }
  return image;
}

// Frame k of render_two_patches: adds 1 to *small / *large when a
// detection holds the small / the large patch's centre.
void count_two_patches(const MotionDetections& detections, int k, int* small, int* large) {
  bool s = false, l = false;
  for (const MotionDetection& det : detections) {
    s = s || contains(det, 156.0, 26.0 + 3.0 * k);
    l = l || contains(det, 40.0 + 3.0 * k, 50.0);
  }
  *small += s;
  *large += l;
}

}  // namespace

TEST_CASE("the per-region cap of the points on B: a large region gives its strongest few, counted; a small one keeps all") {
  constexpr int kW = 192, kH = 144;
  MotionDetectorConfig uncapped, capped;
  uncapped.moving_lk_points_per_frame = capped.moving_lk_points_per_frame = cap::kMaxMovingPoints;
  uncapped.moving_lk_points_per_region = 0;
  capped.moving_lk_points_per_region = 8;  // under the large patch's candidates, over the small one's
  Fixture all(kW, kH, uncapped), f(kW, kH, capped);
  int small_found = 0, large_found = 0, frames = 0, capped_frames = 0;
  for (int k = 0; k < 8; ++k) {
    const Image frame = render_two_patches(kW, kH, k);
    all.step(frame, k / 30.0);
    const MotionFrameStatus status = f.step(frame, k / 30.0);
    if (k < 2) continue;
    REQUIRE_MESSAGE(status == MotionFrameStatus::kOk, to_string(status));
    ++frames;
    const MotionDiagnostics& d = f.diagnostics;
    CHECK(all.diagnostics.candidates_over_region_cap == 0);
    CHECK(d.candidates_over_budget == 0);
    // Every candidate is tracked or counted.
    const int uncapped_tracked = all.diagnostics.candidates - all.diagnostics.candidates_dropped;
    const int capped_tracked = d.candidates - d.candidates_dropped - d.candidates_over_region_cap;
    CHECK(d.candidates == all.diagnostics.candidates);
    CHECK(capped_tracked < uncapped_tracked);
    capped_frames += d.candidates_over_region_cap > 0;
    count_two_patches(f.detections, k, &small_found, &large_found);
  }
  CHECK(capped_frames == frames);
  // Both objects are still reported: the large one's box is its region's extent.
  CHECK(small_found >= frames - 1);
  CHECK(large_found >= frames - 1);
}

TEST_CASE("the LK budget of the points on B: more candidates than the budget track exactly the budget, the same ones every run, counted, and a small object keeps its points") {
  constexpr int kW = 192, kH = 144;
  MotionDetectorConfig unbounded, bounded;
  unbounded.moving_lk_points_per_frame = cap::kMaxMovingPoints;
  bounded.moving_lk_points_per_frame = 12;  // under the large patch's candidates alone
  unbounded.moving_lk_points_per_region = bounded.moving_lk_points_per_region = 0;  // the frame's budget alone
  Fixture all(kW, kH, unbounded), f(kW, kH, bounded), again(kW, kH, bounded);
  int over_budget_frames = 0, small_found = 0, large_found = 0, frames = 0;
  for (int k = 0; k < 8; ++k) {
    const Image frame = render_two_patches(kW, kH, k);
    all.step(frame, k / 30.0);
    const MotionFrameStatus status = f.step(frame, k / 30.0);
    again.step(frame, k / 30.0);
    if (k < 2) continue;
    REQUIRE_MESSAGE(status == MotionFrameStatus::kOk, to_string(status));
    ++frames;
    const MotionDiagnostics& d = f.diagnostics;
    // The unbounded detector sees more candidates than the budget on this frame.
    REQUIRE(all.diagnostics.candidates - all.diagnostics.candidates_dropped > bounded.moving_lk_points_per_frame);
    CHECK(all.diagnostics.candidates_over_budget == 0);
    // Exactly the budget is tracked; the rest is counted, none silently lost.
    CHECK(d.candidates - d.candidates_dropped - d.candidates_over_budget == bounded.moving_lk_points_per_frame);
    CHECK(d.candidates_tracked <= bounded.moving_lk_points_per_frame);
    over_budget_frames += d.candidates_over_budget > 0;
    // Deterministic: a second detector on the same frames chose the same points.
    CHECK(again.diagnostics.candidates_over_budget == d.candidates_over_budget);
    CHECK(again.diagnostics.candidates_tracked == d.candidates_tracked);
    CHECK(again.diagnostics.moving_points == d.moving_points);
    REQUIRE(again.detections.size() == f.detections.size());
    for (std::size_t i = 0; i < f.detections.size(); ++i) {
      CHECK(again.detections[i].x_px == f.detections[i].x_px);
      CHECK(again.detections[i].y_px == f.detections[i].y_px);
    }
    // The small patch, next to a large region that alone fills the budget,
    // keeps enough points to be reported (each region's strongest first).
    count_two_patches(f.detections, k, &small_found, &large_found);
  }
  CHECK(over_budget_frames == frames);
  CHECK(f.detector->over_budget_frames() == static_cast<std::uint32_t>(frames));
  CHECK(all.detector->over_budget_frames() == 0);
  CHECK(small_found >= frames - 1);
  CHECK(large_found >= frames - 1);
}
