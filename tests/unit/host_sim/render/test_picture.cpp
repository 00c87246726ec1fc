// host_sim/render/picture: drawn primitives set the pixels they should and no
// others; anything outside the canvas (or NaN) is clipped away safely; text
// draws visible glyphs; the canvas saves as PPM.
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "host_sim/render/picture.hpp"
#include "tests/support/temp_folder.hpp"

using loom::Point2f;
using loom::host::Picture;
using loom::host::Rgb;
namespace colour = loom::host::colour;

namespace {

int count_pixels(const Picture& picture, Rgb c) {
  int n = 0;
  for (int y = 0; y < picture.height_px(); ++y)
    for (int x = 0; x < picture.width_px(); ++x) n += picture.pixel(x, y) == c ? 1 : 0;
  return n;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

TEST_CASE("picture: a horizontal line sets exactly the pixels between its end points") {
  Picture picture(20, 10);
  picture.draw_line(3, 4, 12, 4, colour::kRed);
  for (int x = 0; x < 20; ++x) CHECK((picture.pixel(x, 4) == colour::kRed) == (x >= 3 && x <= 12));
  CHECK(count_pixels(picture, colour::kRed) == 10);
}

TEST_CASE("picture: a Bresenham line is one pixel per step along its longer axis, both ends included") {
  Picture picture(30, 30);
  picture.draw_line(25, 2, 5, 12, colour::kGreen);  // right to left, shallow
  CHECK(picture.pixel(25, 2) == colour::kGreen);
  CHECK(picture.pixel(5, 12) == colour::kGreen);
  CHECK(count_pixels(picture, colour::kGreen) == 21);
  for (int x = 5; x <= 25; ++x) {  // one pixel per column, near the ideal line
    int in_column = 0;
    for (int y = 0; y < 30; ++y)
      if (picture.pixel(x, y) == colour::kGreen) {
        ++in_column;
        CHECK(std::abs(y - (2 + (25 - x) * 0.5)) <= 0.5);
      }
    CHECK(in_column == 1);
  }
}

TEST_CASE("picture: lines reaching far outside the canvas are clipped, and NaN lines draw nothing") {
  Picture picture(16, 12);
  picture.draw_line(-1e9, 5, 1e9, 5, colour::kWhite);  // crosses the whole canvas
  CHECK(count_pixels(picture, colour::kWhite) == 16);
  picture.draw_line(-50, -50, -10, 80, colour::kRed);  // entirely left of the canvas
  picture.draw_line(100, 0, 200, 11, colour::kRed);
  picture.draw_line(kNaN, 0, 5, 5, colour::kRed);
  picture.draw_line(0, 0, std::numeric_limits<double>::infinity(), 5, colour::kRed);
  picture.draw_line(-1e308, 0, 1e308, 0, colour::kRed);  // the difference overflows a double
  CHECK(count_pixels(picture, colour::kRed) == 0);
  picture.draw_line(-10, -10, 30, 30, colour::kBlue);  // the diagonal, clipped at both ends
  CHECK(picture.pixel(0, 0) == colour::kBlue);
  CHECK(picture.pixel(11, 11) == colour::kBlue);
}

TEST_CASE("picture: a rectangle outline sets its border and leaves its inside alone") {
  Picture picture(20, 20);
  picture.draw_rect(12, 15, 4, 5, colour::kYellow);  // corners in any order
  for (const auto& p : {std::pair<int, int>{4, 5}, {12, 5}, {4, 15}, {12, 15}, {8, 5}, {4, 10}, {12, 10}, {8, 15}})
    CHECK(picture.pixel(p.first, p.second) == colour::kYellow);
  CHECK(picture.pixel(8, 10) == colour::kBlack);
  CHECK(count_pixels(picture, colour::kYellow) == 2 * 9 + 2 * 9);
}

TEST_CASE("picture: a filled rectangle blends with alpha and is clipped to the canvas") {
  Picture picture(10, 10);
  picture.fill(Rgb{100, 0, 200});
  picture.fill_rect(-5, -5, 3, 2, colour::kWhite, 0.5f);
  CHECK(picture.pixel(0, 0) == Rgb{178, 128, 228});
  CHECK(picture.pixel(3, 2) == Rgb{178, 128, 228});
  CHECK(picture.pixel(4, 2) == Rgb{100, 0, 200});
  CHECK(picture.pixel(3, 3) == Rgb{100, 0, 200});
  CHECK(count_pixels(picture, Rgb{178, 128, 228}) == 4 * 3);
  picture.fill_rect(0, 0, 9, 9, colour::kRed, 1.0f);
  CHECK(count_pixels(picture, colour::kRed) == 100);
  picture.fill_rect(0, 0, 9, 9, colour::kBlue, 0.0f);  // fully transparent
  CHECK(count_pixels(picture, colour::kRed) == 100);
  picture.fill_rect(-1e30, -1e30, 1e30, 1e30, colour::kGreen, 2.0f);  // alpha clamped to 1
  CHECK(count_pixels(picture, colour::kGreen) == 100);
}

TEST_CASE("picture: a circle passes through its four extreme points and not its centre") {
  Picture picture(40, 40);
  picture.draw_circle(20, 20, 8, colour::kCyan);
  CHECK(picture.pixel(28, 20) == colour::kCyan);
  CHECK(picture.pixel(12, 20) == colour::kCyan);
  CHECK(picture.pixel(20, 28) == colour::kCyan);
  CHECK(picture.pixel(20, 12) == colour::kCyan);
  CHECK(picture.pixel(20, 20) == colour::kBlack);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x)
      if (picture.pixel(x, y) == colour::kCyan) CHECK(std::abs(std::hypot(x - 20, y - 20) - 8.0) < 1.0);
}

TEST_CASE("picture: circles far outside, huge or NaN are safe and draw nothing on the canvas") {
  Picture picture(32, 24);
  picture.draw_circle(16, 12, 1e12, colour::kRed);  // the outline is far off the canvas
  picture.draw_circle(-1000, -1000, 5, colour::kRed);
  picture.draw_circle(kNaN, 5, 5, colour::kRed);
  picture.draw_circle(5, 5, -3, colour::kRed);
  picture.draw_circle(5, 5, std::numeric_limits<double>::infinity(), colour::kRed);
  CHECK(count_pixels(picture, colour::kRed) == 0);
  picture.draw_circle(0, 0, 10, colour::kBlue);  // a quarter of it shows
  CHECK(picture.pixel(10, 0) == colour::kBlue);
  CHECK(picture.pixel(0, 10) == colour::kBlue);
}

TEST_CASE("picture: a cross marks its centre and the ends of both arms") {
  Picture picture(20, 20);
  picture.draw_cross(10, 10, 3, colour::kMagenta);
  for (const auto& p : {std::pair<int, int>{10, 10}, {7, 10}, {13, 10}, {10, 7}, {10, 13}})
    CHECK(picture.pixel(p.first, p.second) == colour::kMagenta);
  CHECK(count_pixels(picture, colour::kMagenta) == 13);
  picture.draw_cross(0, 0, 5, colour::kYellow);  // clipped at the corner
  CHECK(count_pixels(picture, colour::kYellow) == 11);
}

TEST_CASE("picture: a polygon outline visits every vertex and closes") {
  Picture picture(30, 30);
  const Point2f hull[] = {{5, 5}, {25, 5}, {25, 20}, {5, 20}};
  picture.draw_polygon(loom::Span<const Point2f>(hull, 4), colour::kGreen);
  for (const Point2f& p : hull) CHECK(picture.pixel(static_cast<int>(p.x), static_cast<int>(p.y)) == colour::kGreen);
  CHECK(picture.pixel(5, 12) == colour::kGreen);  // the closing edge
  CHECK(picture.pixel(15, 12) == colour::kBlack);
}

TEST_CASE("picture: text draws glyph dots inside its box, and different text looks different") {
  Picture picture(120, 30);
  const char* text = "r=1.25 AB:_-";
  const int right = picture.draw_text(2, 3, text, colour::kWhite);
  CHECK(right == 2 + Picture::text_width_px(text));
  CHECK(Picture::text_width_px(text) == 12 * 6 - 1);
  const int dots = count_pixels(picture, colour::kWhite);
  CHECK(dots > 40);
  for (int y = 0; y < picture.height_px(); ++y)
    for (int x = 0; x < picture.width_px(); ++x)
      if (picture.pixel(x, y) == colour::kWhite) {
        CHECK(x >= 2);
        CHECK(x < right);
        CHECK(y >= 3);
        CHECK(y < 3 + Picture::kGlyphHeight_px);
      }

  Picture dash(10, 10);
  dash.draw_text(0, 0, "-", colour::kRed);
  CHECK(count_pixels(dash, colour::kRed) == 5);
  for (int x = 0; x < 5; ++x) CHECK(dash.pixel(x, 3) == colour::kRed);

  Picture one(10, 10), seven(10, 10), lower(10, 10), upper(10, 10);
  one.draw_text(0, 0, "1", colour::kRed);
  seven.draw_text(0, 0, "7", colour::kRed);
  lower.draw_text(0, 0, "k", colour::kRed);
  upper.draw_text(0, 0, "K", colour::kRed);
  CHECK(std::vector<std::uint8_t>(one.data(), one.data() + 300) !=
        std::vector<std::uint8_t>(seven.data(), seven.data() + 300));
  CHECK(std::vector<std::uint8_t>(lower.data(), lower.data() + 300) ==
        std::vector<std::uint8_t>(upper.data(), upper.data() + 300));
}

TEST_CASE("picture: scaled, multi-line and off-canvas text is safe") {
  Picture picture(40, 40);
  picture.draw_text(0, 0, "8\n8", colour::kWhite, 2);
  CHECK(picture.pixel(0, 2) == colour::kWhite);                  // '8' row 1, left column, scaled
  CHECK(picture.pixel(0, 16 + 2) == colour::kWhite);             // the second line, 8 dots lower
  CHECK(Picture::text_width_px("8\n888", 2) == 3 * 12 - 2);
  const int before = count_pixels(picture, colour::kWhite);
  picture.draw_text(-1000000000, 5, "0123456789", colour::kWhite, 99);
  picture.draw_text(35, 35, "WXYZ", colour::kWhite);  // mostly off the right/bottom edge
  picture.draw_text(0, 0, nullptr, colour::kWhite);
  CHECK(count_pixels(picture, colour::kWhite) >= before);
}

TEST_CASE("picture: unknown characters are drawn as '?', so nothing silently disappears") {
  Picture unknown(10, 10), question(10, 10);
  unknown.draw_text(0, 0, "#", colour::kRed);
  question.draw_text(0, 0, "?", colour::kRed);
  CHECK(count_pixels(unknown, colour::kRed) > 0);
  CHECK(std::vector<std::uint8_t>(unknown.data(), unknown.data() + 300) ==
        std::vector<std::uint8_t>(question.data(), question.data() + 300));
}

TEST_CASE("picture: a canvas made from a grey frame shows the frame in grey") {
  std::vector<std::uint8_t> grey(6 * 4);
  for (std::size_t i = 0; i < grey.size(); ++i) grey[i] = static_cast<std::uint8_t>(i * 10);
  const Picture picture(loom::GreyImageView{grey.data(), 6, 4, 6});
  REQUIRE(picture.valid());
  CHECK(picture.width_px() == 6);
  CHECK(picture.height_px() == 4);
  CHECK(picture.pixel(5, 3) == Rgb{230, 230, 230});
  CHECK(picture.pixel(1, 0) == Rgb{10, 10, 10});
  CHECK(picture.pixel(-1, 0) == colour::kBlack);  // outside reads as black
  const Picture empty(loom::GreyImageView{});
  CHECK_FALSE(empty.valid());
}

TEST_CASE("picture: caller-given storage is drawn into and saved as PPM") {
  loom::test::TempFolder folder;
  REQUIRE(folder.ok());
  std::vector<std::uint8_t> storage(8 * 5 * 3, 0);
  Picture picture(storage.data(), 8, 5);
  picture.set_pixel(7, 4, colour::kBlue);
  picture.set_pixel(8, 4, colour::kRed);  // outside: ignored
  CHECK(storage[(4 * 8 + 7) * 3 + 2] == 255);
  picture.draw_grey(loom::GreyImageView{storage.data(), 2, 2, 2}, 100, 100);  // entirely outside
  const std::string path = folder.file("p.ppm");
  REQUIRE(picture.write_ppm(path.c_str()) == loom::hal::sim::PgmError::kOk);
  struct stat info {};
  REQUIRE(::stat(path.c_str(), &info) == 0);
  CHECK(info.st_size == static_cast<off_t>(std::string("P6\n8 5\n255\n").size() + storage.size()));
  Picture nothing(nullptr, 8, 5);
  CHECK(nothing.write_ppm(path.c_str()) == loom::hal::sim::PgmError::kWriteFailed);
}
