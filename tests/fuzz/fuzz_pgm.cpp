// Fuzz target: the PGM reader (hal/sim/pgm_io.hpp parse_pgm and
// parse_pgm_info, the header parser and pixel checks read_pgm shares;
// docs/data-formats.md, "Frames"). The input is a whole file's bytes.
// Contract checked:
//   - a refusal has a reason text (describe) and leaves the destination's size;
//   - the header alone and the whole file agree: a header refused by
//     parse_pgm_info is refused by parse_pgm with the same error;
//   - an accepted image is within the destination and the format's limits,
//     and written back as P5 with maxval 255 it parses to the same pixels.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "hal/sim/pgm_io.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

using loom::hal::sim::PgmDetail;
using loom::hal::sim::PgmError;
using loom::hal::sim::PgmInfo;

// The destination's capacity; a stride wider than the width exercises the
// row-by-row copy. Larger headers must give kTooLarge, never a write past it.
constexpr int kCapacityWidth_px = 64;
constexpr int kCapacityHeight_px = 48;
constexpr int kStride_bytes = 80;

std::uint8_t g_pixels[kStride_bytes * kCapacityHeight_px];
std::uint8_t g_again[kStride_bytes * kCapacityHeight_px];

loom::MutableGreyImage destination(std::uint8_t* pixels) {
  loom::MutableGreyImage image;
  image.data = pixels;
  image.width_px = kCapacityWidth_px;
  image.height_px = kCapacityHeight_px;
  image.stride_bytes = kStride_bytes;
  return image;
}

bool header_error(PgmError e) {
  return e != PgmError::kOk && e != PgmError::kTooLarge && e != PgmError::kTruncated &&
         e != PgmError::kTrailingBytes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const long size_bytes = static_cast<long>(size);
  PgmInfo info;
  PgmDetail info_detail;
  const PgmError info_error = loom::hal::sim::parse_pgm_info(data, size_bytes, &info, &info_detail);

  loom::MutableGreyImage image = destination(g_pixels);
  PgmDetail detail;
  const PgmError error = loom::hal::sim::parse_pgm(data, size_bytes, &image, &detail);

  if (info_error != PgmError::kOk) {
    LOOM_FUZZ_CHECK(error == info_error, "a header refused alone is refused the same way in the whole file");
  } else {
    LOOM_FUZZ_CHECK(!header_error(error), "a header accepted alone is accepted in the whole file");
    LOOM_FUZZ_CHECK(info.width_px > 0 && info.height_px > 0, "an accepted header has a positive size");
    LOOM_FUZZ_CHECK(info.max_value >= 1 && info.max_value <= 255, "an accepted header is 8-bit");
    LOOM_FUZZ_CHECK(info.data_offset_bytes > 0 && info.data_offset_bytes <= size_bytes &&
                        info.data_offset_bytes <= loom::hal::sim::kMaxPgmHeaderBytes,
                    "the pixels start inside the input, after a bounded header");
  }

  if (error != PgmError::kOk) {
    char reason[256];
    loom::hal::sim::describe(error, detail, reason, sizeof reason);
    LOOM_FUZZ_CHECK(reason[0] != '\0', "a refusal has a reason text");
    LOOM_FUZZ_CHECK(image.width_px == kCapacityWidth_px && image.height_px == kCapacityHeight_px,
                    "a refusal leaves the destination's size");
    return 0;
  }
  LOOM_FUZZ_CHECK(image.width_px == info.width_px && image.height_px == info.height_px,
                  "the image has the header's size");
  LOOM_FUZZ_CHECK(image.width_px <= kCapacityWidth_px && image.height_px <= kCapacityHeight_px,
                  "the image fits the destination");
  LOOM_FUZZ_CHECK(long(image.width_px) * image.height_px + info.data_offset_bytes == size_bytes,
                  "an accepted file is exactly header + width x height bytes");

  // Written back as P5, maxval 255: the same pixels again.
  char header[64];
  const int header_chars = std::snprintf(header, sizeof header, "P5\n%d %d\n255\n", image.width_px, image.height_px);
  std::vector<std::uint8_t> file(header, header + header_chars);
  for (int y = 0; y < image.height_px; ++y)
    file.insert(file.end(), image.data + y * kStride_bytes, image.data + y * kStride_bytes + image.width_px);
  loom::MutableGreyImage again = destination(g_again);
  const PgmError again_error = loom::hal::sim::parse_pgm(file.data(), static_cast<long>(file.size()), &again);
  LOOM_FUZZ_CHECK(again_error == PgmError::kOk, "an accepted image written back parses again");
  LOOM_FUZZ_CHECK(again.width_px == image.width_px && again.height_px == image.height_px, "the same size again");
  for (int y = 0; y < image.height_px; ++y)
    LOOM_FUZZ_CHECK(std::memcmp(again.data + y * kStride_bytes, image.data + y * kStride_bytes,
                                static_cast<std::size_t>(image.width_px)) == 0,
                    "the same pixels again");
  return 0;
}
