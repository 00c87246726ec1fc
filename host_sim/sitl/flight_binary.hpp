// The onboard program as a child of `loom_sim sitl`: its command line, and
// starting (fork + exec), watching and stopping it (SIGTERM, then SIGKILL
// after a grace period). The key names are loom_flight's (docs/onboard.md,
// "Configuration keys"); flight_binary_arguments() is the one place that
// builds them.
#pragma once
#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

#include "host_sim/flight/scenario.hpp"
#include "host_sim/sitl/sitl_rules.hpp"

namespace loom::host::sitl {

struct FlightBinaryArgs {
  std::string frames_socket;
  std::uint16_t link_port = 14540;  // loom_flight listens here; the autopilot sends to it
  AutopilotKind autopilot = AutopilotKind::kPx4;
  int width_px = 320;
  int height_px = 240;
  double fps_hz = 30.0;
  double fov_diag_deg = 92.0;
  // The scenario's mission for loom_flight's `mission` key: its waypoints
  // in the SITL world's NED frame, which is the frame the simulated
  // autopilot reports LOCAL_POSITION_NED in (autopilot_link.cpp sends the
  // vehicle model's position_ned_m as it is). Empty for a hover scenario:
  // loom_flight holds where it takes over, for hold_s.
  std::vector<NedPoint> mission;
  double cruise_speed_mps = 2.0;
  double hold_s = 0.0;                  // hover scenarios: the hold's duration
  std::string policy = "free_zone_only";  // loom_flight's `policy` (parse_decision_policy)
  int rc_enable_channel = 0;            // the pilot's enable switch the simulated RC reports (0: none)
  // loom_flight's max_altitude_m; 0: not passed (its 3 m default, a room's).
  // Outdoors: the highest waypoint + kOutdoorClimbRoom_m.
  double max_altitude_m = 0.0;
};
// Room above an outdoor mission for the reactive climb and a planned
// detour (m): the encounters' airspace, 15 m over a 6 m mission
// (docs/closed-loop.md, "Encounters").
inline constexpr double kOutdoorClimbRoom_m = 9.0;

// The scenario's camera for loom_flight: its size, rate and diagonal field
// of view (both name it fov_diag_deg); its mission and cruise speed, or its hold.
FlightBinaryArgs flight_binary_args_for(const Scenario& scenario);
// "x,y,z;x,y,z" in m, as loom_flight's `mission` key takes it.
std::string mission_text(const std::vector<NedPoint>& waypoints);

// --camera stream:PATH --link udp://:PORT --autopilot A --mode fly --width W
// --height H --fps F --fov_diag_deg D --policy P, then --mission X,Y,Z;...
// --cruise_speed_mps V (straight) or --hold_s S (hover), --max_altitude_m
// A when set, without the program's name.
std::vector<std::string> flight_binary_arguments(const FlightBinaryArgs& args);

// The loom_flight beside the running executable (/proc/self/exe's folder).
std::string default_flight_binary();

// True when `path` is an executable regular file; else false with a reason.
bool check_executable(const std::string& path, std::string* error);

class ChildProcess {
 public:
  ChildProcess() = default;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();  // stops it if still running

  // fork + execv(path, [path, args...]); false with a reason when the path
  // is not an executable file or fork fails.
  bool start(const std::string& path, const std::vector<std::string>& args, std::string* error);
  // Non-blocking: true when it has exited (status in *how: "exit status N"
  // or "killed by signal N").
  bool exited(std::string* how);
  // SIGTERM, up to grace_s for it to exit, then SIGKILL; the exit as text.
  std::string stop(double grace_s);
  pid_t pid() const { return pid_; }

 private:
  static std::string describe(int status);

  pid_t pid_ = -1;
  bool reaped_ = false;
  std::string how_;
};

}  // namespace loom::host::sitl
