// host_sim/flight/flight_plot: the three views are written as well-formed SVG,
// with one polyline per trajectory plus the mission path; a known world
// point lands where the view's own tick labels say it should; obstacles are
// outlined (moving ones also at the end time); labels are escaped; an
// unwritable folder is reported.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "host_sim/flight/flight_plot.hpp"
#include "tests/support/temp_folder.hpp"

using loom::NedPoint;
using loom::host::flight_plot_svg;
using loom::host::PlotInput;
using loom::host::PlotTrajectory;
using loom::host::PlotView;
using loom::host::SceneObject;
using loom::host::ShapeKind;
using loom::host::TrajectorySample;
using loom::host::write_flight_plots;

namespace {

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Tags nest and close, quotes inside tags pair up (a small XML check, enough
// for the generated subset: no CDATA, no comments).
bool well_formed(const std::string& svg) {
  std::vector<std::string> open;
  std::size_t at = 0;
  while ((at = svg.find('<', at)) != std::string::npos) {
    const std::size_t end = svg.find('>', at);
    if (end == std::string::npos) return false;
    const std::string tag = svg.substr(at + 1, end - at - 1);
    at = end + 1;
    if (count_of(tag, "\"") % 2 != 0 || tag.find('<') != std::string::npos) return false;
    if (tag.empty()) return false;
    if (tag[0] == '?') continue;
    const std::string name = tag.substr(tag[0] == '/' ? 1 : 0, tag.find_first_of(" />", 1) - (tag[0] == '/' ? 1 : 0));
    if (tag[0] == '/') {
      if (open.empty() || open.back() != name) return false;
      open.pop_back();
    } else if (tag.back() != '/') {
      open.push_back(name);
    }
  }
  return open.empty();
}

double attribute(const std::string& element, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t at = element.find(key);
  REQUIRE(at != std::string::npos);
  return std::strtod(element.c_str() + at + key.size(), nullptr);
}

struct Tick {
  double position_px;
  double value_m;
};

// The <text class="tick-h|tick-v"> labels: their position and the value they print.
std::vector<Tick> ticks(const std::string& svg, const std::string& cls, const char* coordinate) {
  std::vector<Tick> out;
  const std::string key = "<text class=\"" + cls + "\"";
  for (std::size_t at = svg.find(key); at != std::string::npos; at = svg.find(key, at + 1)) {
    const std::size_t close = svg.find('>', at);
    const std::string element = svg.substr(at, close - at);
    out.push_back({attribute(element, coordinate), std::strtod(svg.c_str() + close + 1, nullptr)});
  }
  return out;
}

// Maps a value through the two outermost ticks (the axis as the reader sees it).
double from_ticks(const std::vector<Tick>& t, double value_m) {
  REQUIRE(t.size() >= 2);
  const Tick& a = t.front();
  const Tick& b = t.back();
  return a.position_px + (value_m - a.value_m) / (b.value_m - a.value_m) * (b.position_px - a.position_px);
}

// The first point of the polyline with this class.
void first_point(const std::string& svg, const std::string& cls, double* x_px, double* y_px) {
  const std::string key = "<polyline class=\"" + cls + "\" points=\"";
  const std::size_t at = svg.find(key);
  REQUIRE(at != std::string::npos);
  char* end = nullptr;
  *x_px = std::strtod(svg.c_str() + at + key.size(), &end);
  REQUIRE(*end == ',');
  *y_px = std::strtod(end + 1, nullptr);
}

PlotInput sample_input() {
  PlotInput input;
  input.title = "panel_left_right";
  PlotTrajectory a;
  a.label = "seed 1";
  a.colour_index = 0;
  for (int i = 0; i <= 20; ++i)
    a.samples.push_back({0.5 * i, 1.0 * i, (i > 6 && i < 12) ? 0.8 : 0.0, -1.5});
  PlotTrajectory b = a;
  b.label = "seed 2";
  b.colour_index = 1;
  for (TrajectorySample& s : b.samples) s.y_m = -s.y_m;
  input.trajectories = {a, b};
  SceneObject panel;
  panel.shape = ShapeKind::kPanel;
  panel.x_m = 9.0;
  panel.size_m = {0.1, 0.5, 1.8};
  input.obstacles.push_back(panel);
  input.waypoints_ned = {NedPoint{0.0f, 0.0f, -1.5f}, NedPoint{20.0f, 0.0f, -1.5f}};
  return input;
}

}  // namespace

TEST_CASE("flight plot: three SVG files are written, well formed, with a viewBox") {
  loom::test::TempFolder folder;
  REQUIRE(folder.ok());
  std::string error;
  REQUIRE(write_flight_plots(folder.path(), "run1_", sample_input(), &error));
  for (const char* view : {"front", "top", "side"}) {
    const std::string svg = read_all(folder.file(std::string("run1_") + view + ".svg"));
    INFO(view);
    REQUIRE_FALSE(svg.empty());
    CHECK(svg.rfind("<?xml", 0) == 0);
    CHECK(count_of(svg, "<svg ") == 1);
    CHECK(svg.find("viewBox=\"0 0 900.00 480.00\"") != std::string::npos);
    CHECK(svg.find("</svg>") != std::string::npos);
    CHECK(well_formed(svg));
    CHECK(svg.find(view) != std::string::npos);  // the title names the view
  }
}

TEST_CASE("flight plot: one polyline per trajectory and one for the mission path") {
  PlotInput input = sample_input();
  CHECK(count_of(flight_plot_svg(input, PlotView::kTop), "<polyline") == 3);
  CHECK(count_of(flight_plot_svg(input, PlotView::kTop), "<polyline class=\"trajectory\"") == 2);
  PlotTrajectory broken;
  broken.samples = {{0.0, std::numeric_limits<double>::quiet_NaN(), 0.0, -1.0}};
  input.trajectories.push_back(broken);  // nothing finite to draw
  input.waypoints_ned.clear();
  const std::string svg = flight_plot_svg(input, PlotView::kSide);
  CHECK(count_of(svg, "<polyline") == 2);
  CHECK(count_of(svg, "class=\"mission\"") == 0);
  CHECK(well_formed(svg));
}

TEST_CASE("flight plot: a known world point is drawn where the axis ticks put it") {
  PlotInput input = sample_input();
  input.trajectories.resize(1);
  input.trajectories[0].samples.insert(input.trajectories[0].samples.begin(), TrajectorySample{0.0, 3.0, -1.25, -2.0});
  struct Case {
    PlotView view;
    double h_m, v_m;
  };
  // The point (x 3, y -1.25, altitude 2) in each view's axes.
  for (const Case& c : {Case{PlotView::kFront, -1.25, 2.0}, Case{PlotView::kTop, 3.0, -1.25},
                        Case{PlotView::kSide, 3.0, 2.0}}) {
    const std::string svg = flight_plot_svg(input, c.view);
    INFO(loom::host::to_string(c.view));
    double x_px = 0.0, y_px = 0.0;
    first_point(svg, "trajectory", &x_px, &y_px);
    CHECK(x_px == doctest::Approx(from_ticks(ticks(svg, "tick-h", "x"), c.h_m)).epsilon(1e-3));
    CHECK(y_px == doctest::Approx(from_ticks(ticks(svg, "tick-v", "y"), c.v_m)).epsilon(1e-3));
  }
}

TEST_CASE("flight plot: altitude grows up the page and the top view's +y (right of the path) grows down") {
  const PlotInput input = sample_input();
  const std::vector<Tick> side = ticks(flight_plot_svg(input, PlotView::kSide), "tick-v", "y");
  const std::vector<Tick> top = ticks(flight_plot_svg(input, PlotView::kTop), "tick-v", "y");
  REQUIRE(side.size() >= 2);
  REQUIRE(top.size() >= 2);
  CHECK((side.back().value_m > side.front().value_m) == (side.back().position_px < side.front().position_px));
  CHECK((top.back().value_m > top.front().value_m) == (top.back().position_px > top.front().position_px));
}

TEST_CASE("flight plot: obstacles are outlined, a moving one also where it is at the end") {
  PlotInput input = sample_input();
  SceneObject walker;
  walker.x_m = 15.0;
  walker.velocity_mps = {-1.0, 0.0, 0.0};
  input.obstacles.push_back(walker);
  SceneObject pillar;
  pillar.shape = ShapeKind::kCylinder;
  pillar.x_m = 5.0;
  pillar.y_m = 2.0;
  pillar.size_m = {0.4, 0.4, 3.0};
  input.obstacles.push_back(pillar);
  input.end_time_s = 4.0;

  const std::string top = flight_plot_svg(input, PlotView::kTop);
  CHECK(count_of(top, "class=\"obstacle\"") == 3);
  CHECK(count_of(top, "class=\"obstacle-end\"") == 1);
  CHECK(count_of(top, "<ellipse class=\"obstacle\"") == 1);  // the pillar is round from above

  // The walker's end outline is 4 m further down -x than its start outline.
  const std::string side = flight_plot_svg(input, PlotView::kSide);
  const std::vector<Tick> h = ticks(side, "tick-h", "x");
  const std::size_t end_at = side.find("<rect class=\"obstacle-end\"");
  REQUIRE(end_at != std::string::npos);
  const std::string end_rect = side.substr(end_at, side.find('>', end_at) - end_at);
  const double centre_px = attribute(end_rect, "x") + 0.5 * attribute(end_rect, "width");
  CHECK(centre_px == doctest::Approx(from_ticks(h, 11.0)).epsilon(1e-3));
  CHECK(side.find("moving obstacle at t = 4.0 s") != std::string::npos);
}

TEST_CASE("flight plot: legend labels are escaped and name every trajectory") {
  PlotInput input = sample_input();
  input.trajectories[0].label = "a<b & \"c\"";
  const std::string svg = flight_plot_svg(input, PlotView::kFront);
  CHECK(svg.find("a&lt;b &amp; &quot;c&quot;") != std::string::npos);
  CHECK(svg.find("seed 2") != std::string::npos);
  CHECK(svg.find("mission path") != std::string::npos);
  CHECK(well_formed(svg));
}

TEST_CASE("flight plot: an empty input still gives a valid plot") {
  const std::string svg = flight_plot_svg(PlotInput{}, PlotView::kFront);
  CHECK(well_formed(svg));
  CHECK(count_of(svg, "<polyline") == 0);
  CHECK(ticks(svg, "tick-h", "x").size() >= 2);
}

TEST_CASE("flight plot: a folder that cannot be written is reported with the path") {
  std::string error;
  CHECK_FALSE(write_flight_plots("/nonexistent_loom_dir", "p_", sample_input(), &error));
  CHECK(error.find("/nonexistent_loom_dir/p_front.svg") != std::string::npos);
}
