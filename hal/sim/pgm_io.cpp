// See pgm_io.hpp. Netpbm P5: "P5" ws width ws height ws maxval one-ws pixels,
// with '#' comments allowed in the header.
#include "hal/sim/pgm_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

namespace loom::hal::sim {
namespace {

constexpr int kHeaderBytes = 512;
constexpr long kMaxDimension_px = 16384;

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// Reads up to n bytes, retrying short reads; returns bytes read or -1.
long read_fully(int fd, void* buffer, long n) {
  long total = 0;
  auto* p = static_cast<unsigned char*>(buffer);
  while (total < n) {
    const ssize_t got = ::read(fd, p + total, static_cast<size_t>(n - total));
    if (got < 0) return -1;
    if (got == 0) break;
    total += got;
  }
  return total;
}

bool write_fully(int fd, const void* buffer, long n) {
  long total = 0;
  const auto* p = static_cast<const unsigned char*>(buffer);
  while (total < n) {
    const ssize_t put = ::write(fd, p + total, static_cast<size_t>(n - total));
    if (put <= 0) return false;
    total += put;
  }
  return true;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

// Parses one header number at *pos, skipping white space and comments.
bool parse_number(const char* header, long length, long* pos, long* value) {
  long i = *pos;
  while (i < length) {
    if (is_space(header[i])) {
      ++i;
    } else if (header[i] == '#') {
      while (i < length && header[i] != '\n') ++i;
    } else {
      break;
    }
  }
  if (i >= length || header[i] < '0' || header[i] > '9') return false;
  long v = 0;
  while (i < length && header[i] >= '0' && header[i] <= '9') {
    v = v * 10 + (header[i] - '0');
    if (v > 1000000) return false;
    ++i;
  }
  *value = v;
  *pos = i;
  return true;
}

PgmError parse_header(const char* header, long length, PgmInfo* info) {
  // The magic is a token of its own: "P55 5 255" is not a 5x5 P5 file.
  if (length < 3 || header[0] != 'P' || header[1] != '5' || !(is_space(header[2]) || header[2] == '#'))
    return PgmError::kBadMagic;
  long pos = 2;
  long w = 0, h = 0, maxval = 0;
  if (!parse_number(header, length, &pos, &w) || !parse_number(header, length, &pos, &h) ||
      !parse_number(header, length, &pos, &maxval))
    return PgmError::kBadHeader;
  // Exactly one white-space byte separates maxval from the pixels.
  if (pos >= length || !is_space(header[pos])) return PgmError::kBadHeader;
  if (w <= 0 || h <= 0 || w > kMaxDimension_px || h > kMaxDimension_px) return PgmError::kBadHeader;
  if (maxval <= 0 || maxval > 255) return PgmError::kUnsupportedMaxval;
  info->width_px = static_cast<int>(w);
  info->height_px = static_cast<int>(h);
  info->max_value = static_cast<int>(maxval);
  info->data_offset_bytes = pos + 1;
  return PgmError::kOk;
}

PgmError read_header(int fd, PgmInfo* info) {
  char header[kHeaderBytes];
  const long got = read_fully(fd, header, kHeaderBytes);
  if (got < 0) return PgmError::kOpenFailed;
  return parse_header(header, got, info);
}

}  // namespace

const char* to_string(PgmError error) {
  switch (error) {
    case PgmError::kOk: return "ok";
    case PgmError::kOpenFailed: return "cannot open or read the file";
    case PgmError::kBadMagic: return "not a binary PGM (magic P5 expected)";
    case PgmError::kBadHeader: return "malformed PGM header (width, height, maxval)";
    case PgmError::kUnsupportedMaxval: return "only 8-bit PGM (maxval 1..255) is supported";
    case PgmError::kTooLarge: return "image larger than the frame buffer";
    case PgmError::kTruncated: return "truncated: fewer pixel bytes than the header says";
    case PgmError::kTrailingBytes: return "trailing bytes after the pixels (wrong size)";
    case PgmError::kWriteFailed: return "cannot write the file";
  }
  return "?";
}

PgmError read_pgm_info(const char* path, PgmInfo* info) {
  Fd fd(::open(path, O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) return PgmError::kOpenFailed;
  return read_header(fd.get(), info);
}

PgmError read_pgm(const char* path, MutableGreyImage* destination) {
  if (destination == nullptr || destination->data == nullptr) return PgmError::kTooLarge;  // no room at all
  Fd fd(::open(path, O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) return PgmError::kOpenFailed;
  PgmInfo info;
  const PgmError header_error = read_header(fd.get(), &info);
  if (header_error != PgmError::kOk) return header_error;
  if (info.width_px > destination->width_px || info.height_px > destination->height_px ||
      info.width_px > destination->stride_bytes)
    return PgmError::kTooLarge;
  if (::lseek(fd.get(), info.data_offset_bytes, SEEK_SET) != info.data_offset_bytes)
    return PgmError::kTruncated;
  const int stride = destination->stride_bytes;
  if (stride == info.width_px) {
    const long bytes = long(info.width_px) * info.height_px;
    if (read_fully(fd.get(), destination->data, bytes) != bytes) return PgmError::kTruncated;
  } else {
    for (int y = 0; y < info.height_px; ++y)
      if (read_fully(fd.get(), destination->data + long(y) * stride, info.width_px) != info.width_px)
        return PgmError::kTruncated;
  }
  unsigned char extra = 0;
  if (read_fully(fd.get(), &extra, 1) != 0) return PgmError::kTrailingBytes;
  if (info.max_value != 255) {  // rescale to the full 8-bit range
    for (int y = 0; y < info.height_px; ++y) {
      std::uint8_t* row = destination->data + long(y) * stride;
      for (int x = 0; x < info.width_px; ++x) {
        const int v = row[x] > info.max_value ? info.max_value : row[x];
        row[x] = static_cast<std::uint8_t>((v * 255 + info.max_value / 2) / info.max_value);
      }
    }
  }
  destination->width_px = info.width_px;
  destination->height_px = info.height_px;
  return PgmError::kOk;
}

PgmError write_pgm(const char* path, const GreyImageView& image) {
  if (!image.valid()) return PgmError::kWriteFailed;
  Fd fd(::open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (fd.get() < 0) return PgmError::kWriteFailed;
  char header[64];
  const int n = std::snprintf(header, sizeof header, "P5\n%d %d\n255\n", image.width_px, image.height_px);
  if (!write_fully(fd.get(), header, n)) return PgmError::kWriteFailed;
  for (int y = 0; y < image.height_px; ++y)
    if (!write_fully(fd.get(), image.row(y), image.width_px)) return PgmError::kWriteFailed;
  return PgmError::kOk;
}

PgmError write_ppm(const char* path, const std::uint8_t* rgb, int width_px, int height_px) {
  if (rgb == nullptr || width_px <= 0 || height_px <= 0) return PgmError::kWriteFailed;
  Fd fd(::open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (fd.get() < 0) return PgmError::kWriteFailed;
  char header[64];
  const int n = std::snprintf(header, sizeof header, "P6\n%d %d\n255\n", width_px, height_px);
  if (!write_fully(fd.get(), header, n)) return PgmError::kWriteFailed;
  if (!write_fully(fd.get(), rgb, long(width_px) * height_px * 3)) return PgmError::kWriteFailed;
  return PgmError::kOk;
}

}  // namespace loom::hal::sim
