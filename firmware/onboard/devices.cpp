// See devices.hpp. The two switches below (open_camera, open_autopilot) are
// the only places that name a driver; the camera and link values' syntax
// is in source_syntax.cpp.
#include "firmware/onboard/devices.hpp"

#include <cstdio>
#include <cstring>


namespace loom::fw::onboard {

bool Devices::open_camera(const OnboardConfig& config, char* error, std::size_t error_size) {
  CameraSource source;
  char why[160];
  if (!parse_camera_source(config.camera, &source, why, sizeof why)) {
    std::snprintf(error, error_size, "camera = %s: %s", config.camera, why);
    return false;
  }
  switch (source.kind) {
    case CameraSourceKind::kFrames: {
      hal::sim::RecordedCameraConfig recorded;
      recorded.frame_rate_hz = config.fps_hz;
      const hal::sim::RecordingOpenResult opened = recorded_camera_.open(source.path, recorded);
      if (!opened.ok()) {
        std::snprintf(error, error_size, "camera = %s: %s", config.camera, opened.message.c_str());
        return false;
      }
      camera_ = &recorded_camera_;
      return true;
    }
    case CameraSourceKind::kV4l2: {
      // docs/board-port.md, "Cameras": GREY or YUYV at the configured size.
      hal::posix::V4l2CameraConfig v4l2;
      v4l2.width_px = config.width_px;
      v4l2.height_px = config.height_px;
      if (!v4l2_node_.open(source.path)) {
        std::snprintf(error, error_size, "camera = %s: %s", config.camera, v4l2_node_.last_error());
        return false;
      }
      if (!v4l2_camera_.start(v4l2)) {
        std::snprintf(error, error_size, "camera = %s: %s", config.camera, v4l2_camera_.last_error());
        return false;
      }
      camera_ = &v4l2_camera_;
      return true;
    }
    case CameraSourceKind::kStream:
      if (!stream_camera_.open(source.path, config.width_px, config.height_px)) {
        std::snprintf(error, error_size, "camera = %s: %s", config.camera, stream_camera_.last_error());
        return false;
      }
      camera_ = &stream_camera_;
      return true;
  }
  return false;
}

bool Devices::open_autopilot(const OnboardConfig& config, char* error, std::size_t error_size) {
  hal::posix::LinkUrl url;
  hal::posix::ErrorText why;
  if (!hal::posix::parse_link_url(config.link, &url, &why)) {
    std::snprintf(error, error_size, "link = %s: %s", config.link, why.c_str());
    return false;
  }
  if (config.run_mode() == Mode::kReplay) {
    // Nothing is sent: the recording autopilot keeps what would have been,
    // against a still, valid vehicle state (as loom_sim replay does).
    hal::VehicleState still;
    still.valid = true;
    recording_autopilot_.set_state(still);
    autopilot_ = &recording_autopilot_;
    return true;
  }
  // PX4 offboard (docs.px4.io, "Offboard Mode") and ArduPilot GUIDED
  // (ardupilot.org, "Copter Commands in Guided Mode") over the board
  // port's link (docs/autopilot.md, "Construction and the loop").
  hal::ByteLink* link = url_link_.open(config.link);
  if (link == nullptr) {
    std::snprintf(error, error_size, "link = %s: cannot open it: %s", config.link, url_link_.last_error());
    return false;
  }
  hal::autopilot_mavlink::MavlinkAutopilotConfig driver;
  driver.datagram_link = url.kind == hal::posix::LinkKind::kUdp;  // whole datagrams: flush the parser after each
  driver.px4_prestream_s = config.test_px4_prestream_s;
  const auto mode = config.run_mode() == Mode::kFly ? hal::autopilot_mavlink::AutopilotMode::kFly
                                                    : hal::autopilot_mavlink::AutopilotMode::kAdvisory;
  const auto kind = config.autopilot_kind() == AutopilotKind::kPx4 ? hal::autopilot_mavlink::AutopilotKind::kPx4
                                                                   : hal::autopilot_mavlink::AutopilotKind::kArduPilot;
  mavlink_autopilot_.emplace(*link, kind, mode, driver);
  autopilot_ = &*mavlink_autopilot_;
  return true;
}

}  // namespace loom::fw::onboard
