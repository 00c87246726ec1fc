// See source_syntax.hpp. Moved out of devices.cpp unchanged, so that the
// configuration's checks need no driver.
#include "firmware/onboard/source_syntax.hpp"

#include <cstdio>
#include <cstring>

#include "hal/posix/link_url.hpp"

namespace loom::fw::onboard {
namespace {

bool starts_with(const char* text, const char* prefix) { return std::strncmp(text, prefix, std::strlen(prefix)) == 0; }

bool refuse(char* why, std::size_t why_size, const char* message) {
  std::snprintf(why, why_size, "%s", message);
  return false;
}

}  // namespace

const char* to_string(CameraSourceKind kind) {
  switch (kind) {
    case CameraSourceKind::kV4l2: return "V4L2 camera";
    case CameraSourceKind::kFrames: return "recorded frames";
    case CameraSourceKind::kStream: return "frame stream";
  }
  return "?";
}

bool parse_camera_source(const char* text, CameraSource* out, char* why, std::size_t why_size) {
  static const char kForms[] = "a V4L2 device (/dev/video0), frames:FOLDER or stream:SOCKET";
  if (starts_with(text, "frames:")) {
    out->kind = CameraSourceKind::kFrames;
    out->path = text + 7;
  } else if (starts_with(text, "stream:")) {
    out->kind = CameraSourceKind::kStream;
    out->path = text + 7;
  } else if (starts_with(text, "/dev/")) {
    out->kind = CameraSourceKind::kV4l2;
    out->path = text;
    if (text[5] == '\0') return refuse(why, why_size, kForms);
  } else {
    return refuse(why, why_size, kForms);
  }
  if (out->path[0] == '\0') {
    std::snprintf(why, why_size, "%s needs a path after the ':' (%s)", to_string(out->kind), kForms);
    return false;
  }
  return true;
}

bool check_camera_text(const char* text, char* why, std::size_t why_size) {
  CameraSource source;
  return parse_camera_source(text, &source, why, why_size);
}

bool check_link_text(const char* text, char* why, std::size_t why_size) {
  hal::posix::LinkUrl url;
  hal::posix::ErrorText error;
  if (hal::posix::parse_link_url(text, &url, &error)) return true;
  return refuse(why, why_size, error.c_str());
}

}  // namespace loom::fw::onboard
