// The decision layer's one obstacle list (algo/avoidance/obstacle_list): the frontal
// detector's obstacle in full-image pixels, then every track.
#include <doctest/doctest.h>

#include "algo/avoidance/obstacle_list.hpp"

TEST_CASE("the obstacle list holds the frontal obstacle in image pixels first, then the tracks with their motion") {
  loom::ExpansionResult frontal;
  frontal.obstacle = true;
  frontal.roi = loom::PixelRect{50, 30, 200, 150};
  frontal.obstacle_box = loom::BoundingBox{10, 20, 60, 90};
  frontal.interval_s = 0.1;
  frontal.scale = 1.05;
  frontal.ttc_s = 2.0;
  loom::TrackReports tracks;
  loom::TrackReport t;
  t.id = 7;
  t.cx_px = 100;
  t.cy_px = 80;
  t.w_px = 20;
  t.h_px = 10;
  t.vx_pxps = 30;
  t.vy_pxps = -5;
  t.expansion_rate_per_s = 0.25f;
  t.time_to_contact_s = 4.0f;
  t.updated = false;
  REQUIRE(tracks.push_back(t));
  loom::ObstacleList list;
  loom::build_obstacle_list(frontal, tracks, &list);
  REQUIRE(list.size() == 2);
  CHECK(list[0].source == loom::ObstacleSource::kFrontal);
  CHECK(list[0].box_px.min_x == doctest::Approx(60.0f));   // 50 + 10
  CHECK(list[0].box_px.max_y == doctest::Approx(120.0f));  // 30 + 90
  CHECK(list[0].expansion_rate_per_s == doctest::Approx(0.5f));  // (1.05 - 1) / 0.1
  CHECK(list[0].ttc_s == doctest::Approx(2.0f));
  CHECK(list[1].source == loom::ObstacleSource::kTrack);
  CHECK(list[1].id == 7u);
  CHECK(list[1].box_px.min_x == doctest::Approx(90.0f));
  CHECK(list[1].box_px.min_y == doctest::Approx(75.0f));
  CHECK(list[1].vx_pxps == doctest::Approx(30.0f));
  CHECK(list[1].coasting);
  CHECK(list[1].ttc_s == doctest::Approx(4.0f));
}

TEST_CASE("without a frontal obstacle the list holds only the tracks, and it is rebuilt from empty each time") {
  loom::ExpansionResult frontal;
  loom::TrackReports tracks;
  loom::ObstacleList list;
  loom::ObstacleEntry stale;
  REQUIRE(list.push_back(stale));
  loom::build_obstacle_list(frontal, tracks, &list);
  CHECK(list.empty());
}
