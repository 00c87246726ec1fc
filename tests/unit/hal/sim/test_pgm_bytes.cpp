// hal/sim/pgm_io's parser over bytes in memory (parse_pgm, parse_pgm_info;
// the fuzz target's entry, docs/fuzzing.md) answers as the file reader
// does: the same error, reason and pixels for the same bytes.
#include <doctest/doctest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "hal/sim/pgm_io.hpp"
#include "tests/support/temp_folder.hpp"

using loom::MutableGreyImage;
using loom::hal::sim::PgmDetail;
using loom::hal::sim::PgmError;
using loom::hal::sim::PgmInfo;
using loom::test::pgm_bytes;
using loom::test::TempFolder;

namespace {

struct Outcome {
  PgmError error = PgmError::kOk;
  std::string reason;
  int width_px = 0, height_px = 0;
  std::vector<std::uint8_t> pixels;  // the whole destination, padding included
};

// A 16 x 8 destination with 4 bytes of padding a row, pre-filled so that
// untouched bytes show.
constexpr int kWidth_px = 16, kHeight_px = 8, kStride_bytes = 20;

Outcome finish(PgmError error, const PgmDetail& detail, const MutableGreyImage& image,
               const std::vector<std::uint8_t>& pixels) {
  Outcome o;
  o.error = error;
  char reason[256];
  o.reason = loom::hal::sim::describe(error, detail, reason, sizeof reason);
  o.width_px = image.width_px;
  o.height_px = image.height_px;
  o.pixels = pixels;
  return o;
}

Outcome from_file(const TempFolder& folder, const std::string& contents) {
  REQUIRE(folder.write("f.pgm", contents));
  std::vector<std::uint8_t> pixels(kStride_bytes * kHeight_px, 0xAB);
  MutableGreyImage image{pixels.data(), kWidth_px, kHeight_px, kStride_bytes};
  PgmDetail detail;
  const PgmError error = loom::hal::sim::read_pgm(folder.file("f.pgm").c_str(), &image, &detail);
  return finish(error, detail, image, pixels);
}

Outcome from_bytes(const std::string& contents) {
  std::vector<std::uint8_t> pixels(kStride_bytes * kHeight_px, 0xAB);
  MutableGreyImage image{pixels.data(), kWidth_px, kHeight_px, kStride_bytes};
  PgmDetail detail;
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(contents.data());
  const PgmError error = loom::hal::sim::parse_pgm(bytes, static_cast<long>(contents.size()), &image, &detail);
  return finish(error, detail, image, pixels);
}

}  // namespace

TEST_CASE("pgm bytes: parse_pgm gives read_pgm's error, reason, size and pixels on the same bytes") {
  TempFolder folder;
  REQUIRE(folder.ok());
  std::string ramp;
  for (int i = 0; i < 6; ++i) ramp += static_cast<char>(i * 3);  // values above maxval 10 are clipped
  const std::vector<std::string> inputs = {
      pgm_bytes("P5\n16 8\n255\n", 128, 'a'),                    // fills the destination
      "P5 # c\n3 2\n10\n" + ramp,                                // maxval 10: rescaled
      pgm_bytes("P5\n4 4\n255\n", 15),                           // truncated
      pgm_bytes("P5\n4 4\n255\n", 17),                           // one byte too many
      pgm_bytes("P5\r\n2 1\r\n255\r\n", 2),                      // CRLF after maxval
      pgm_bytes("P5\n17 1\n255\n", 17),                          // wider than the destination
      "P2\n1 1\n255\n0\n", "P5\n1 1\n256\n ", "P55 5 255\n", "P5\n0 1\n255\n", "",
      "P5\n#" + std::string(70000, 'c') + "\n1 1\n255\n.",       // header longer than 64 KiB
  };
  for (const std::string& input : inputs) {
    CAPTURE(input.substr(0, 24));
    const Outcome file = from_file(folder, input);
    const Outcome bytes = from_bytes(input);
    CHECK(bytes.error == file.error);
    CHECK(bytes.reason == file.reason);
    CHECK(bytes.width_px == file.width_px);
    CHECK(bytes.height_px == file.height_px);
    CHECK(bytes.pixels == file.pixels);
  }
}

TEST_CASE("pgm bytes: the header alone, and no bytes at all") {
  PgmInfo info;
  const std::string header = "P5\n# comment\n7 3\n200\n";
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(header.data());
  REQUIRE(loom::hal::sim::parse_pgm_info(bytes, static_cast<long>(header.size()), &info) == PgmError::kOk);
  CHECK(info.width_px == 7);
  CHECK(info.height_px == 3);
  CHECK(info.max_value == 200);
  CHECK(info.data_offset_bytes == static_cast<long>(header.size()));
  CHECK(loom::hal::sim::parse_pgm_info(nullptr, 0, &info) == PgmError::kBadMagic);
  std::uint8_t pixel = 0;
  MutableGreyImage image{&pixel, 1, 1, 1};
  CHECK(loom::hal::sim::parse_pgm(nullptr, 0, &image) == PgmError::kBadMagic);
  CHECK(loom::hal::sim::parse_pgm(bytes, static_cast<long>(header.size()), nullptr) == PgmError::kTooLarge);
}
