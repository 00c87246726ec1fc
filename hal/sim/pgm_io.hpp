// Binary PGM (P5, 8-bit) reading and writing for the simulation port and
// the host tools. POSIX read/write into caller-owned buffers: no heap, so a
// replay stays allocation-free after start-up. Every malformed file gets a
// named error; nothing is silently cropped or padded.
#pragma once
#include <cstdint>

#include "core/image_view.hpp"

namespace loom::hal::sim {

enum class PgmError : std::uint8_t {
  kOk,
  kOpenFailed,        // missing or unreadable file
  kBadMagic,          // not "P5" (P2 ASCII is not accepted either)
  kBadHeader,         // width/height/maxval missing, not numbers, or absurd
  kUnsupportedMaxval, // only 8-bit (maxval 1..255)
  kTooLarge,          // bigger than the destination buffer
  kTruncated,         // fewer pixel bytes than the header promises
  kTrailingBytes,     // more bytes than the header promises
  kWriteFailed,
};

const char* to_string(PgmError error);

struct PgmInfo {
  int width_px = 0;
  int height_px = 0;
  int max_value = 0;
  long data_offset_bytes = 0;
};

// Reads only the header (to size buffers at start-up).
PgmError read_pgm_info(const char* path, PgmInfo* info);

// Reads the pixels into `destination` (its width/height are the capacity; on
// success they are set to the file's size). Fails with kTooLarge rather than crop.
PgmError read_pgm(const char* path, MutableGreyImage* destination);

// Writes an 8-bit P5 file.
PgmError write_pgm(const char* path, const GreyImageView& image);

// Writes a colour P6 file from packed RGB rows (3 bytes a pixel).
PgmError write_ppm(const char* path, const std::uint8_t* rgb, int width_px, int height_px);

}  // namespace loom::hal::sim
