// See flight_binary.hpp.
#include "host_sim/sitl/flight_binary.hpp"

#include <algorithm>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "core/math_constants.hpp"

namespace loom::host::sitl {
namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace

FlightBinaryArgs flight_binary_args_for(const Scenario& scenario) {
  FlightBinaryArgs args;
  args.width_px = scenario.camera.width_px;
  args.height_px = scenario.camera.height_px;
  args.fps_hz = scenario.camera.fps_hz;
  args.fov_diag_deg = scenario.camera.fov_diag_deg;
  if (scenario.kind == ScenarioKind::kStraight) args.mission = scenario.waypoints_ned;
  args.cruise_speed_mps = scenario.cruise_speed_mps;
  args.hold_s = scenario.hold_duration_s;
  if (scenario.world.environment.kind == EnvironmentKind::kOutdoor) {
    double highest_m = -scenario.start_ned.z_m;
    for (const NedPoint& p : scenario.waypoints_ned) highest_m = std::max(highest_m, double(-p.z_m));
    args.max_altitude_m = highest_m + kOutdoorClimbRoom_m;
  }
  return args;
}

std::string mission_text(const std::vector<NedPoint>& waypoints) {
  std::string text;
  for (const NedPoint& p : waypoints) {
    if (!text.empty()) text += ";";
    text += number(p.x_m) + "," + number(p.y_m) + "," + number(p.z_m);
  }
  return text;
}

std::vector<std::string> flight_binary_arguments(const FlightBinaryArgs& a) {
  std::vector<std::string> words = {"--camera", "stream:" + a.frames_socket,
                                    "--link", "udp://:" + std::to_string(a.link_port),
                                    "--autopilot", to_string(a.autopilot),
                                    "--mode", "fly",
                                    "--width", std::to_string(a.width_px),
                                    "--height", std::to_string(a.height_px),
                                    "--fps", number(a.fps_hz),
                                    "--fov_diag_deg", number(a.fov_diag_deg),
                                    "--policy", a.policy};
  if (!a.mission.empty()) {
    words.insert(words.end(), {"--mission", mission_text(a.mission), "--cruise_speed_mps", number(a.cruise_speed_mps)});
  } else if (a.hold_s > 0.0) {
    words.insert(words.end(), {"--hold_s", number(a.hold_s)});
  }
  if (a.rc_enable_channel > 0) words.insert(words.end(), {"--rc_enable_channel", std::to_string(a.rc_enable_channel)});
  if (a.max_altitude_m > 0.0) words.insert(words.end(), {"--max_altitude_m", number(a.max_altitude_m)});
  return words;
}

std::string default_flight_binary() {
  char path[4096];
  const ssize_t n = ::readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) return "loom_flight";
  std::string self(path, std::size_t(n));
  const std::size_t slash = self.rfind('/');
  return (slash == std::string::npos ? std::string(".") : self.substr(0, slash)) + "/loom_flight";
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !reaped_) stop(1.0);
}

bool check_executable(const std::string& path, std::string* error) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0) return true;
  *error = "flight binary " + path + ": not an executable file (build loom_flight, or pass --flight-binary PATH "
           "or --no-flight-binary)";
  return false;
}

bool ChildProcess::start(const std::string& path, const std::vector<std::string>& args, std::string* error) {
  if (!check_executable(path, error)) return false;
  std::vector<std::string> words;
  words.push_back(path);
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    *error = "fork failed";
    return false;
  }
  if (pid == 0) {
    ::execv(path.c_str(), argv.data());
    ::_exit(127);
  }
  pid_ = pid;
  reaped_ = false;
  return true;
}

std::string ChildProcess::describe(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "status " + std::to_string(status);
}

bool ChildProcess::exited(std::string* how) {
  if (pid_ <= 0) return false;
  if (!reaped_) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) != pid_) return false;
    reaped_ = true;
    how_ = describe(status);
  }
  *how = how_;
  return true;
}

std::string ChildProcess::stop(double grace_s) {
  std::string how;
  if (pid_ <= 0) return "not started";
  if (exited(&how)) return how;
  ::kill(pid_, SIGTERM);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (std::chrono::steady_clock::now() < until) {
    if (exited(&how)) return how + " after SIGTERM";
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid_, SIGKILL);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  reaped_ = true;
  how_ = describe(status);
  return how_ + " (SIGKILL after " + number(grace_s) + " s)";
}

}  // namespace loom::host::sitl
