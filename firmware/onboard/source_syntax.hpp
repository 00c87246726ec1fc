// The syntax of the camera and link values of loom_flight's configuration
// (docs/onboard.md, "Configuration keys"): the key table checks them as it
// parses, before any device is opened (devices.hpp opens them). No OS
// calls, no heap: the fuzz target of the configuration links this alone
// (tests/fuzz/, docs/fuzzing.md).
#pragma once
#include <cstddef>
#include <cstdint>

namespace loom::fw::onboard {

enum class CameraSourceKind : std::uint8_t { kV4l2, kFrames, kStream };
const char* to_string(CameraSourceKind kind);

struct CameraSource {
  CameraSourceKind kind = CameraSourceKind::kV4l2;
  const char* path = nullptr;  // into the parsed text: the device, the folder or the socket
};

// `camera` values: /dev/videoN (V4L2), frames:FOLDER, stream:SOCKET.
bool parse_camera_source(const char* text, CameraSource* out, char* why, std::size_t why_size);
// The key table's syntax checks: the camera source, and the link URL as the
// board port reads it (hal/posix/link_url.hpp: udp://:PORT,
// udp://A.B.C.D:PORT, serial:DEVICE:BAUD).
bool check_camera_text(const char* text, char* why, std::size_t why_size);
bool check_link_text(const char* text, char* why, std::size_t why_size);

}  // namespace loom::fw::onboard
