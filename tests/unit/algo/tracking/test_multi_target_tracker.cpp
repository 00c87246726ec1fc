// Multi-target tracking of image boxes (algo/tracking/multi_target_tracker.hpp, seed
// 001 section III.2): the optimal assignment, gating, the lifecycle through
// dropouts, crossing targets, capacity and the expansion rate.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "algo/tracking/multi_target_tracker.hpp"

using namespace loom;

namespace {

constexpr double kDt = 1.0 / 30.0;

BoundingBox box_at(double cx, double cy, double w, double h) {
  BoundingBox b;
  b.min_x = static_cast<float>(cx - w / 2);
  b.max_x = static_cast<float>(cx + w / 2);
  b.min_y = static_cast<float>(cy - h / 2);
  b.max_y = static_cast<float>(cy + h / 2);
  return b;
}

struct Frame {
  std::vector<BoundingBox> boxes;
  Span<const BoundingBox> span() const { return Span<const BoundingBox>(boxes.data(), boxes.size()); }
};

const TrackReport* find_id(const TrackReports& r, std::uint32_t id) {
  for (const TrackReport& t : r)
    if (t.id == id) return &t;
  return nullptr;
}

double brute_force_min_cost(const std::vector<double>& cost, int n) {
  std::vector<int> perm(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) perm[static_cast<std::size_t>(i)] = i;
  double best = std::numeric_limits<double>::infinity();
  do {
    double sum = 0;
    for (int r = 0; r < n; ++r) sum += cost[static_cast<std::size_t>(r * n + perm[static_cast<std::size_t>(r)])];
    best = std::min(best, sum);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

}  // namespace

TEST_CASE("track assignment: the Hungarian method finds the optimum where greedy best-first fails") {
  // Greedy takes the cheapest pair (0,0) = 1 and is left with (1,1) = 100:
  // 101. The optimum crosses: (0,1) + (1,0) = 2 + 2 = 4.
  const double cost[4] = {1, 2, 2, 100};
  int row_to_col[2] = {-1, -1};
  REQUIRE(min_cost_assignment(Span<const double>(cost, 4), 2, Span<int>(row_to_col, 2)));
  CHECK(row_to_col[0] == 1);
  CHECK(row_to_col[1] == 0);
}

TEST_CASE("track assignment: the Hungarian cost equals brute force over all permutations") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + trial % 7;
    std::vector<double> cost(static_cast<std::size_t>(n * n));
    for (double& c : cost) c = trial % 3 == 0 ? std::round(u(rng)) : u(rng);  // some with ties
    std::vector<int> row_to_col(static_cast<std::size_t>(n), -1);
    REQUIRE(min_cost_assignment(Span<const double>(cost.data(), cost.size()), n,
                                Span<int>(row_to_col.data(), row_to_col.size())));
    std::vector<int> seen(static_cast<std::size_t>(n), 0);
    double sum = 0;
    for (int r = 0; r < n; ++r) {
      const int c = row_to_col[static_cast<std::size_t>(r)];
      REQUIRE(c >= 0);
      REQUIRE(c < n);
      ++seen[static_cast<std::size_t>(c)];
      sum += cost[static_cast<std::size_t>(r * n + c)];
    }
    CHECK(std::all_of(seen.begin(), seen.end(), [](int s) { return s == 1; }));  // a permutation
    CHECK(sum == doctest::Approx(brute_force_min_cost(cost, n)));
  }
  const double bad[1] = {std::numeric_limits<double>::quiet_NaN()};
  int out[1];
  CHECK_FALSE(min_cost_assignment(Span<const double>(bad, 1), 1, Span<int>(out, 1)));
  CHECK_FALSE(min_cost_assignment(Span<const double>(bad, 1), kMaxAssignmentSize + 1, Span<int>(out, 1)));
}

TEST_CASE("track box IoU: identical boxes 1, disjoint 0, half-shifted 1/3") {
  const BoundingBox a = box_at(10, 10, 10, 10);
  CHECK(box_iou(a, a) == doctest::Approx(1.0));
  CHECK(box_iou(a, box_at(30, 10, 10, 10)) == doctest::Approx(0.0));
  // Shifted by half a width: intersection 50, union 150.
  CHECK(box_iou(a, box_at(15, 10, 10, 10)) == doctest::Approx(50.0 / 150.0));
}

TEST_CASE("tracker: a target is confirmed after M hits, keeps its id through 3 missing frames, and is deleted after more") {
  MultiTargetTracker tracker;  // defaults: 3 hits within 0.15 s, coast 0.18 s
  const MultiTargetTrackerConfig& c = tracker.config();
  // Frames the coast lasts at this frame rate (5 at 30 Hz).
  const int coast_frames = static_cast<int>(std::floor(c.max_coast_s / kDt + 1e-9));
  REQUIRE(coast_frames >= 3);
  TrackReports out;
  int frame = 0;
  auto target = [&](int k) { return box_at(100 + 2.0 * k, 80 + 1.0 * k, 24, 16); };
  std::uint32_t id = 0;
  for (; frame < 10; ++frame) {
    const BoundingBox b = target(frame);
    REQUIRE(tracker.step(frame * kDt, Span<const BoundingBox>(&b, 1), &out));
    if (frame + 1 < c.confirm_hits) CHECK(out.empty());  // tentative: not reported
  }
  REQUIRE(out.size() == 1);
  id = out[0].id;
  CHECK(out[0].hits == 10);
  CHECK(out[0].age_frames == 10);
  CHECK(out[0].vx_pxps == doctest::Approx(60.0).epsilon(0.05).scale(0));  // 2 px per frame at 30 Hz
  CHECK(out[0].vy_pxps == doctest::Approx(30.0).epsilon(0.05).scale(0));

  float last_std_px = out[0].centre_std_px;
  CHECK(last_std_px > 0.0f);
  for (int miss = 1; miss <= 3; ++miss, ++frame) {  // three missing frames: coasting
    REQUIRE(tracker.step(frame * kDt, Span<const BoundingBox>(), &out));
    REQUIRE(out.size() == 1);
    CHECK(out[0].centre_std_px > last_std_px);  // the prediction grows less certain with each miss
    last_std_px = out[0].centre_std_px;
    CHECK(out[0].id == id);
    CHECK_FALSE(out[0].updated);
    CHECK(out[0].misses == miss);
    CHECK(out[0].cx_px == doctest::Approx(100 + 2.0 * frame).epsilon(0.01).scale(0));  // the prediction follows it
  }
  {
    const BoundingBox b = target(frame);
    REQUIRE(tracker.step(frame * kDt, Span<const BoundingBox>(&b, 1), &out));
    ++frame;
    REQUIRE(out.size() == 1);
    CHECK(out[0].id == id);  // the same target, the same id
    CHECK(out[0].updated);
    CHECK(out[0].misses == 0);
  }
  for (int miss = 1; miss <= coast_frames + 1; ++miss, ++frame) {
    REQUIRE(tracker.step(frame * kDt, Span<const BoundingBox>(), &out));
    if (miss <= coast_frames) {
      CHECK(out.size() == 1);
    } else {
      CHECK(out.empty());  // one miss more than the coast allows: deleted
    }
  }
  CHECK(tracker.track_count() == 0);
  CHECK(tracker.counters().deletions == 1);
  // It comes back: a new track with a larger id, confirmed after M hits again.
  for (int k = 0; k < c.confirm_hits; ++k, ++frame) {
    const BoundingBox b = target(frame);
    REQUIRE(tracker.step(frame * kDt, Span<const BoundingBox>(&b, 1), &out));
  }
  REQUIRE(out.size() == 1);
  CHECK(out[0].id > id);
}

TEST_CASE("tracker: a single spurious detection, or two in a row, never becomes a confirmed track") {
  MultiTargetTracker tracker;
  TrackReports out;
  std::uint32_t real_id = 0;
  for (int frame = 0; frame < 30; ++frame) {
    Frame f;
    f.boxes.push_back(box_at(300 - 3.0 * frame, 200, 30, 30));
    if (frame == 8) f.boxes.push_back(box_at(50, 400, 12, 12));  // once
    if (frame == 15 || frame == 16) f.boxes.push_back(box_at(500, 60, 12, 12));  // twice
    REQUIRE(tracker.step(frame * kDt, f.span(), &out));
    if (frame >= 2) {
      REQUIRE(out.size() == 1);  // only the real target is ever reported
      if (real_id == 0) real_id = out[0].id;
      CHECK(out[0].id == real_id);
    }
  }
  CHECK(tracker.counters().births == 3);
  CHECK(tracker.counters().confirmations == 1);
  CHECK(tracker.counters().deletions == 2);  // both tentative tracks ran out of their window
  CHECK(tracker.track_count() == 1);
}

TEST_CASE("tracker: gating rejects a far detection, which starts a new tentative track instead") {
  MultiTargetTracker tracker;
  TrackReports out;
  int frame = 0;
  for (; frame < 6; ++frame) {
    const BoundingBox b = box_at(100, 100, 20, 20);
    REQUIRE(tracker.step(frame * kDt, Span<const BoundingBox>(&b, 1), &out));
  }
  REQUIRE(out.size() == 1);
  const std::uint32_t id = out[0].id;
  const BoundingBox far = box_at(400, 100, 20, 20);
  REQUIRE(tracker.step(frame * kDt, Span<const BoundingBox>(&far, 1), &out));
  REQUIRE(out.size() == 1);
  CHECK(out[0].id == id);
  CHECK_FALSE(out[0].updated);  // not pulled to the far box
  CHECK(out[0].cx_px == doctest::Approx(100.0).epsilon(0.01).scale(0));
  CHECK(tracker.counters().births == 2);
  CHECK(tracker.track_count() == 2);
  CHECK(tracker.counters().fallback_associations == 0);
}

TEST_CASE("tracker: a box that halves in size in one frame stays with its track through the fallback gate") {
  // A cluster that loses half its corners: the centre moves a little, the
  // size far beyond the Gaussian size noise.
  MultiTargetTracker tracker;
  TrackReports out;
  int frame = 0;
  for (; frame < 10; ++frame) {
    const BoundingBox b = box_at(200, 150, 80, 60);
    REQUIRE(tracker.step(frame * kDt, Span<const BoundingBox>(&b, 1), &out));
  }
  REQUIRE(out.size() == 1);
  const std::uint32_t id = out[0].id;
  const BoundingBox half = box_at(190, 150, 40, 60);
  REQUIRE(tracker.step(frame * kDt, Span<const BoundingBox>(&half, 1), &out));
  REQUIRE(out.size() == 1);
  CHECK(out[0].id == id);
  CHECK(out[0].updated);
  CHECK(tracker.counters().fallback_associations == 1);
  CHECK(tracker.counters().births == 1);
}

TEST_CASE("tracker: two crossing targets keep their ids through the crossing") {
  MultiTargetTracker tracker;
  TrackReports out;
  // A goes right, B goes left, 4 px apart vertically, 150 px/s each: their
  // 20 px boxes overlap for about 4 frames around frame 30.
  auto a_x = [](int k) { return 100.0 + 5.0 * k; };
  auto b_x = [](int k) { return 400.0 - 5.0 * k; };
  std::uint32_t id_a = 0, id_b = 0;
  for (int frame = 0; frame < 60; ++frame) {
    const BoundingBox a = box_at(a_x(frame), 200, 20, 20);
    const BoundingBox b = box_at(b_x(frame), 204, 20, 20);
    // The order of detections carries no identity. (Built at construction:
    // GCC 12 for armhf warns, wrongly, of a null memmove in an assignment
    // from an initializer list into an empty vector, and -Werror stops the build.)
    const Frame f{frame % 2 == 0 ? std::vector<BoundingBox>{a, b} : std::vector<BoundingBox>{b, a}};
    REQUIRE(tracker.step(frame * kDt, f.span(), &out));
    if (frame < 2) continue;
    REQUIRE(out.size() == 2);
    if (id_a == 0) {
      id_a = out[0].cx_px < out[1].cx_px ? out[0].id : out[1].id;
      id_b = id_a == out[0].id ? out[1].id : out[0].id;
    }
    const TrackReport* ta = find_id(out, id_a);
    const TrackReport* tb = find_id(out, id_b);
    REQUIRE(ta != nullptr);
    REQUIRE(tb != nullptr);
    CHECK(ta->cx_px == doctest::Approx(a_x(frame)).epsilon(0.02).scale(0));
    CHECK(tb->cx_px == doctest::Approx(b_x(frame)).epsilon(0.02).scale(0));
    if (frame > 5) {
      CHECK(ta->vx_pxps > 100.0);
      CHECK(tb->vx_pxps < -100.0);
    }
  }
  CHECK(id_a != id_b);
  CHECK(tracker.counters().births == 2);
}

TEST_CASE("tracker: a full track table refuses new tracks and counts them; excess detections are counted") {
  MultiTargetTracker tracker;
  TrackReports out;
  Frame grid, other;
  for (int i = 0; i < cap::kMaxTracks; ++i) {
    grid.boxes.push_back(box_at(20 + 40.0 * (i % 8), 20 + 40.0 * (i / 8), 10, 10));
    other.boxes.push_back(box_at(20 + 40.0 * (i % 8), 600 + 40.0 * (i / 8), 10, 10));
  }
  REQUIRE(tracker.step(0.0, grid.span(), &out));
  CHECK(tracker.track_count() == std::size_t(cap::kMaxTracks));
  CHECK(tracker.counters().refused_births == 0);
  REQUIRE(tracker.step(kDt, other.span(), &out));  // none gates with a grid track
  CHECK(tracker.track_count() == std::size_t(cap::kMaxTracks));
  CHECK(tracker.counters().refused_births == std::uint32_t(cap::kMaxTracks));
  CHECK(tracker.counters().births == std::uint32_t(cap::kMaxTracks));

  MultiTargetTracker second;
  Frame many;
  for (int i = 0; i < cap::kMaxMotionClusters + 8; ++i) many.boxes.push_back(box_at(15 + 30.0 * i, 50, 10, 10));
  REQUIRE(second.step(0.0, many.span(), &out));
  CHECK(second.counters().dropped_detections == 8);
  CHECK(second.track_count() == std::size_t(cap::kMaxMotionClusters));
}

TEST_CASE("tracker: track ids are unique and increase with birth") {
  MultiTargetTracker tracker;
  TrackReports out;
  Frame f;
  for (int i = 0; i < 5; ++i) f.boxes.push_back(box_at(50 + 100.0 * i, 50, 20, 20));
  for (int frame = 0; frame < 4; ++frame) REQUIRE(tracker.step(frame * kDt, f.span(), &out));
  REQUIRE(out.size() == 5);
  for (std::size_t i = 1; i < out.size(); ++i) CHECK(out[i].id > out[i - 1].id);
}

TEST_CASE("tracker: the reported expansion rate of a growing box matches the analytic rate and gives its TTC") {
  // Looming at constant speed: w = f S / (Z0 - V t) grows hyperbolically and
  // its rate d ln w / dt = V / (Z0 - V t) = 1 / TTC. Z0 = 20 m, V = 4 m/s,
  // f S = 400 px m: at t = 2 s, TTC = 3 s and the rate 1/3 per second.
  MultiTargetTracker tracker;
  TrackReports out;
  const double z0 = 20, v = 4, fs = 400;
  for (int frame = 0; frame <= 60; ++frame) {
    const double t = frame * kDt;
    const double w = fs / (z0 - v * t);
    const BoundingBox b = box_at(320, 240, w, w);
    REQUIRE(tracker.step(t, Span<const BoundingBox>(&b, 1), &out));
  }
  REQUIRE(out.size() == 1);
  const double ttc = (z0 - v * 2.0) / v;
  CHECK(ttc == doctest::Approx(3.0));
  // The constant-velocity model lags a hyperbola (it believes in linear
  // growth): the rate comes out a little low and the TTC a little late, here
  // by about 7 %; a linearly growing box is followed exactly
  // (test_box_kalman.cpp).
  CHECK(out[0].expansion_rate_per_s == doctest::Approx(1.0 / ttc).epsilon(0.1).scale(0));
  CHECK(out[0].expansion_rate_per_s < 1.0 / ttc);
  CHECK(out[0].time_to_contact_s == doctest::Approx(ttc).epsilon(0.1).scale(0));
}

TEST_CASE("tracker: non-finite detections and non-increasing timestamps are refused and counted") {
  MultiTargetTracker tracker;
  TrackReports out;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  BoundingBox boxes[3] = {box_at(10, 10, 5, 5), box_at(50, 50, 5, 5), box_at(90, 90, 0, 5)};
  boxes[0].min_x = nan;
  REQUIRE(tracker.step(1.0, Span<const BoundingBox>(boxes, 3), &out));
  CHECK(tracker.counters().rejected_detections == 2);
  CHECK(tracker.track_count() == 1);
  CHECK_FALSE(tracker.step(1.0, Span<const BoundingBox>(boxes + 1, 1), &out));
  CHECK_FALSE(tracker.step(0.5, Span<const BoundingBox>(boxes + 1, 1), &out));
  CHECK_FALSE(tracker.step(std::numeric_limits<double>::quiet_NaN(), Span<const BoundingBox>(boxes + 1, 1), &out));
  CHECK(tracker.counters().refused_frames == 3);
  CHECK(tracker.counters().frames == 1);
  CHECK(out.empty());
}

TEST_CASE("tracker: a report carries the frame's detection box beside its filtered box") {
  // A box moving 3 px a frame: the filtered box lags or leads it, the
  // detection box is the detection itself; a coasting track has none.
  MultiTargetTracker tracker;
  TrackReports out;
  for (int k = 0; k < 6; ++k) {
    const double cx = 100.0 + 3.0 * k + (k % 2 == 0 ? 0.8 : -0.8);  // jitter the filter smooths
    const BoundingBox b = box_at(cx, 80.0, 20.0, 10.0);
    REQUIRE(tracker.step(k * kDt, Span<const BoundingBox>(&b, 1), &out));
    if (out.size() == 0) continue;
    const TrackReport& t = out[0];
    CHECK(t.updated);
    CHECK(t.detected_cx_px == doctest::Approx(cx).epsilon(1e-5));
    CHECK(t.detected_cy_px == doctest::Approx(80.0));
    CHECK(t.detected_w_px == doctest::Approx(20.0));
    CHECK(t.detected_h_px == doctest::Approx(10.0));
    CHECK(std::fabs(t.cx_px - t.detected_cx_px) > 1e-3);  // the filter's box is its own
  }
  REQUIRE(out.size() == 1);
  REQUIRE(tracker.step(6 * kDt, Span<const BoundingBox>(), &out));
  REQUIRE(out.size() == 1);
  CHECK_FALSE(out[0].updated);
  CHECK(out[0].detected_w_px == 0.0f);
}
