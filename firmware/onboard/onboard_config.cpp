// See onboard_config.hpp; the keys are documented in docs/onboard.md. The
// key table, one value's parse (set_key), the cross-key checks and the
// printouts; the file's lines and the command line are config_input.cpp,
// the mission's text mission_text.cpp, the app's configuration
// board_app_config.cpp.
#include "firmware/onboard/onboard_config.hpp"

#include <cstdarg>
#include <cstdlib>
#include <cstring>

#include "core/capacities.hpp"
#include "core/decimal_number.hpp"
#include "core/edit_distance.hpp"
#include "firmware/board_profiles.hpp"
#include "firmware/onboard/config_refusal.hpp"
#include "firmware/onboard/source_syntax.hpp"

namespace loom::fw::onboard {
namespace {


bool check_mission_text(const char* text, char* why, std::size_t why_size) {
  NedPoint points[cap::kMaxMissionWaypoints];
  int count = 0;
  return parse_mission(text, points, cap::kMaxMissionWaypoints, &count, why, why_size);
}

bool check_policy_text(const char* text, char* why, std::size_t why_size) {
  DecisionPolicy policy;
  if (parse_decision_policy(text, &policy)) return true;
  std::snprintf(why, why_size, "not a decision policy; policy takes straight, reactive_only, free_zone_only or full");
  return false;
}

using C = OnboardConfig;
// The one table (docs/onboard.md lists it; --help prints it).
const KeySpec kKeys[] = {
    {"mode", KeyType::kChoice, 0, 0, "", "advisory", "fly|advisory|replay",
     "fly: Loom flies velocity setpoints (PX4 offboard / ArduPilot GUIDED) along the mission, or holds where it "
     "took over; advisory: the autopilot flies its mission, Loom sends OBSTACLE_DISTANCE; replay: a recording, "
     "nothing is sent",
     &C::mode, nullptr, nullptr, nullptr},
    {"camera", KeyType::kText, 0, kMaxTextChars - 1, "", "/dev/video0", "",
     "/dev/videoN (V4L2), frames:FOLDER (a recording, docs/data-formats.md) or stream:SOCKET (a Unix-socket frame "
     "stream)",
     nullptr, nullptr, &C::camera, &check_camera_text},
    {"width", KeyType::kInt, 16, cap::kMaxImageWidth_px, "px", "640", "", "frame width the camera delivers",
     &C::width_px, nullptr, nullptr, nullptr},
    {"height", KeyType::kInt, 16, cap::kMaxImageHeight_px, "px", "480", "", "frame height the camera delivers",
     &C::height_px, nullptr, nullptr, nullptr},
    {"fps", KeyType::kReal, 1, 240, "Hz", "30", "", "camera frame rate; the loop ticks at this rate", nullptr,
     &C::fps_hz, nullptr, nullptr},
    // docs/timing-budget.md, "Board profiles": the board's timetable (which
    // task runs on which frame, each budget), checked against fps at start-up.
    {"board", KeyType::kChoice, 0, 0, "", "workstation", kBoardProfileChoices,
     "the board whose timetable the loop runs: pi4 (320x240 at 30 Hz, detect and motion taking turns at 15 Hz), "
     "pi5 and jetson_orin_nano (640x480 at 30 Hz), workstation (every task on every frame)",
     &C::board, nullptr, nullptr, nullptr},
    // 79.3 deg horizontal is the detector's default 92 deg diagonal at 4:3.
    // The detector's ROI is sized from the diagonal field of view (seed 000,
    // section 3.1: a 92 deg diagonal camera), so that is the one given here,
    // as in scenario files and loom_sim's options (docs/onboard.md).
    {"fov_diag_deg", KeyType::kReal, 10, 170, "deg", "92", "",
     "diagonal field of view (ignored when fx is given)", nullptr, &C::fov_diag_deg, nullptr, nullptr},
    {"fx", KeyType::kReal, 0, 20000, "px", "0", "", "focal length in x; 0: from fov_diag_deg", nullptr, &C::fx_px,
     nullptr, nullptr},
    {"fy", KeyType::kReal, 0, 20000, "px", "0", "", "focal length in y; 0: fx", nullptr, &C::fy_px, nullptr,
     nullptr},
    {"cx", KeyType::kReal, 0, cap::kMaxImageWidth_px, "px", "0", "", "principal point x; 0: width / 2", nullptr,
     &C::cx_px, nullptr, nullptr},
    {"cy", KeyType::kReal, 0, cap::kMaxImageHeight_px, "px", "0", "", "principal point y; 0: height / 2", nullptr,
     &C::cy_px, nullptr, nullptr},
    {"link", KeyType::kText, 0, kMaxTextChars - 1, "", "udp://:14540", "",
     "MAVLink link to the autopilot: udp://:PORT (listen), udp://A.B.C.D:PORT or serial:DEVICE:BAUD", nullptr,
     nullptr, &C::link, &check_link_text},
    {"autopilot", KeyType::kChoice, 0, 0, "", "px4", "px4|ardupilot",
     "flight stack on the other end of the link (PX4 offboard, ArduPilot guided)", &C::autopilot, nullptr, nullptr,
     nullptr},
    {"safety_margin_m", KeyType::kReal, 0, 5, "m", "0.2", "",
     "fly: clearance added to the vehicle's half size when sidestepping (Eq. 13-14's 20 cm)", nullptr,
     &C::safety_margin_m, nullptr, nullptr},
    {"mission", KeyType::kText, 0, kMaxMissionChars - 1, "", "", "",
     "fly: waypoints x,y,z;x,y,z in m in the autopilot's local NED frame (z down, at most 0), flown from where Loom "
     "takes over; empty: hold there for hold_s",
     nullptr, nullptr, nullptr, &check_mission_text, &C::mission},
    {"cruise_speed_mps", KeyType::kReal, 0.1, 15, "m/s", "2", "", "fly: speed along the mission (not used by the hold)",
     nullptr, &C::cruise_speed_mps, nullptr, nullptr},
    {"max_altitude_m", KeyType::kReal, 1, 120, "m", "3", "",
     "fly: highest altitude a vertical maneuver or hold may reach", nullptr, &C::max_altitude_m, nullptr, nullptr},
    {"hold_s", KeyType::kReal, 1, 86400, "s", "600", "",
     "fly: how long the hold at the take-over point lasts (then it is held as complete)", nullptr, &C::hold_s,
     nullptr, nullptr},
    {"state_timeout_s", KeyType::kReal, 0.1, 60, "s", "5", "",
     "fly: start-up waits this long for a first valid vehicle state", nullptr, &C::state_timeout_s, nullptr,
     nullptr},
    {"camera_timeout_s", KeyType::kReal, 0.1, 60, "s", "5", "",
     "camera = stream:SOCKET: start-up waits this long for the sender to serve the socket", nullptr,
     &C::camera_timeout_s, nullptr, nullptr},
    {"max_detection_age_s", KeyType::kReal, 0.05, 5, "s", "0.5", "",
     "a detection older than this is stalled perception: hover (safe reaction)", nullptr, &C::max_detection_age_s,
     nullptr, nullptr},
    {"motion", KeyType::kBool, 0, 1, "", "1", "", "moving-obstacle detection and tracking tasks (1: on, 0: off)",
     &C::motion, nullptr, nullptr, nullptr},
    {"policy", KeyType::kText, 0, kMaxTextChars - 1, "", "free_zone_only", "",
     "fly: the decision policy (algo/planning/decision.hpp): straight, reactive_only, free_zone_only or full",
     nullptr, nullptr, &C::policy, &check_policy_text},
    {"commands_csv", KeyType::kText, 0, kMaxTextChars - 1, "", "", "",
     "replay: the commands that would have been sent, written here at the end (empty: not written)", nullptr,
     nullptr, &C::commands_csv, nullptr},
    // docs/onboard.md, "Record mode": the flight as a recording loom_sim replay reads.
    {"record_dir", KeyType::kText, 0, kMaxTextChars - 1, "", "", "",
     "any mode: record the flight into this folder as a recording (frame_N.pgm, timestamps.txt, taken.txt, "
     "telemetry.csv, detections.csv), created if absent; a folder not empty or not writable, and a write that "
     "fails, are said once and the flight goes on unrecorded; empty: no recording",
     nullptr, nullptr, &C::record_dir, nullptr},
    // PX4 needs more than 1 s of setpoints before it grants OFFBOARD (PX4
    // user guide, "Offboard Mode"); a shorter pre-stream is refused. For the
    // end-to-end test that shows the refusal (docs/sitl.md), never a flight.
    {"test_px4_prestream_s", KeyType::kReal, 0, 10, "s", "1", "",
     "test only: PX4 setpoints streamed before OFFBOARD is requested (PX4 refuses less than 1 s)", nullptr,
     &C::test_px4_prestream_s, nullptr, nullptr},
    // docs/autopilot.md, "Whom Loom listens to" and "Mode authority".
    {"autopilot_system_id", KeyType::kInt, 1, 255, "", "1", "",
     "the autopilot's MAVLink system id: vehicle messages from any other system are ignored (counted)",
     &C::autopilot_system_id, nullptr, nullptr, nullptr},
    {"autopilot_component_id", KeyType::kInt, 1, 255, "", "1", "",
     "the autopilot's component id (MAV_COMP_ID_AUTOPILOT1 = 1): vehicle messages from other components are "
     "ignored (counted)",
     &C::autopilot_component_id, nullptr, nullptr, nullptr},
    {"gcs_system_id", KeyType::kInt, 1, 255, "", "255", "",
     "fly: the ground station whose MAV_CMD_USER_1 (31010) enables (param1 = 1) or disables (0) Loom",
     &C::gcs_system_id, nullptr, nullptr, nullptr},
    {"rc_enable_channel", KeyType::kInt, 0, 18, "", "0", "",
     "fly: the RC channel of the pilot's enable switch (RC_CHANNELS; on >= 1700 us, off <= 1300 us); Loom "
     "engages only while it is on, and after a disengagement only after it went off and on again; 0: none",
     &C::rc_enable_channel, nullptr, nullptr, nullptr},
    {"handover_after_s", KeyType::kReal, 0.2, 10, "s", "1", "",
     "fly: without a valid vehicle state (no link, no positions, NaN) for this long, with zero velocity "
     "commanded, Loom hands over to the autopilot's hold (PX4 AUTO.LOITER, ArduPilot LOITER)",
     nullptr, &C::handover_after_s, nullptr, nullptr},
    {"signing_key_file", KeyType::kText, 0, kMaxTextChars - 1, "", "", "",
     "MAVLink 2 signing: a file readable by its owner only (mode 600) holding the 32-byte key as 64 hex digits; "
     "frames are signed, and frames without a valid signature refused; empty: no signing",
     nullptr, nullptr, &C::signing_key_file, nullptr},
    {"signing_link_id", KeyType::kInt, 0, 255, "", "0", "", "MAVLink 2 signing: this link's id in our signatures",
     &C::signing_link_id, nullptr, nullptr, nullptr},
    {"signing_allow_unsigned", KeyType::kBool, 0, 1, "", "0", "",
     "MAVLink 2 signing: 1 also takes unsigned frames (a badly signed one is still refused)",
     &C::signing_allow_unsigned, nullptr, nullptr, nullptr},
};
constexpr std::size_t kKeyCount = sizeof kKeys / sizeof kKeys[0];
static_assert(kKeyCount <= kMaxConfigKeys, "the duplicate check keeps one line per key");

// "1 to 240 Hz", "px4|ardupilot", "at most 255 characters".
void range_text(const KeySpec& k, char* out, std::size_t size) {
  switch (k.type) {
    case KeyType::kInt:
    case KeyType::kReal:
      std::snprintf(out, size, "%g to %g%s%s", k.min, k.max, k.units[0] != '\0' ? " " : "", k.units);
      return;
    case KeyType::kBool: std::snprintf(out, size, "0 or 1"); return;
    case KeyType::kChoice: std::snprintf(out, size, "one of %s", k.choices); return;
    case KeyType::kText: std::snprintf(out, size, "text of at most %g characters", k.max); return;
  }
  out[0] = '\0';
}

// A decimal number only: digits, sign, point and exponent (no hex, no
// "inf" or "nan", which strtod would take), the whole token.
bool decimal_real(const char* text, double* out, bool* not_finite) {
  const DecimalParse parsed = parse_decimal(text, out);  // core/decimal_number.hpp
  *not_finite = parsed == DecimalParse::kNotFinite;
  return parsed == DecimalParse::kOk;
}

bool decimal_integer(const char* text, long* out) {
  const std::size_t n = std::strlen(text);
  if (n == 0 || n > 10) return false;
  std::size_t i = text[0] == '-' || text[0] == '+' ? 1 : 0;
  if (i == n) return false;
  for (; i < n; ++i)
    if (text[i] < '0' || text[i] > '9') return false;
  *out = std::strtol(text, nullptr, 10);
  return true;
}

// Index of `word` among "a|b|c", -1 when absent.
int choice_index(const char* choices, const char* word) {
  const std::size_t n = std::strlen(word);
  int index = 0;
  for (const char* p = choices; *p != '\0'; ++index) {
    const char* bar = std::strchr(p, '|');
    const std::size_t len = bar != nullptr ? static_cast<std::size_t>(bar - p) : std::strlen(p);
    if (len == n && n > 0 && std::strncmp(p, word, n) == 0) return index;
    if (bar == nullptr) break;
    p = bar + 1;
  }
  return -1;
}

}  // namespace

bool fail(ConfigError* error, const char* format, ...) {
  va_list args;
  va_start(args, format);
  std::vsnprintf(error->message, sizeof error->message, format, args);
  va_end(args);
  return false;
}

const char* to_string(Mode mode) {
  switch (mode) {
    case Mode::kFly: return "fly";
    case Mode::kAdvisory: return "advisory";
    case Mode::kReplay: return "replay";
  }
  return "?";
}

const char* text_value(const KeySpec& key, const OnboardConfig& config) {
  if (key.text_field != nullptr) return config.*(key.text_field);
  return key.mission_field != nullptr ? config.*(key.mission_field) : "";
}

Span<const KeySpec> config_keys() { return Span<const KeySpec>(kKeys, kKeyCount); }

const KeySpec* find_key(const char* name) {
  for (const KeySpec& k : kKeys)
    if (std::strcmp(k.name, name) == 0) return &k;
  return nullptr;
}

const char* nearest_key(const char* name) {
  const KeySpec* best = &kKeys[0];
  int best_distance = loom::edit_distance(name, best->name);
  for (const KeySpec& k : kKeys) {
    const int d = loom::edit_distance(name, k.name);
    if (d < best_distance) {
      best = &k;
      best_distance = d;
    }
  }
  return best->name;
}

bool set_key(const char* key, const char* value, const char* where, OnboardConfig* config, ConfigError* error) {
  const KeySpec* k = find_key(key);
  if (k == nullptr && std::strcmp(key, "fov_deg") == 0)
    return fail(error, "%s: the key fov_deg (a horizontal field of view) is now fov_diag_deg, the diagonal field of "
                       "view (92 deg diagonal is 79.3 deg horizontal at 4:3); give the diagonal one",
                where);
  if (k == nullptr) return fail(error, "%s: unknown key '%s' (did you mean '%s'?)", where, key, nearest_key(key));
  char range[96];
  range_text(*k, range, sizeof range);
  switch (k->type) {
    case KeyType::kInt: {
      long v = 0;
      if (!decimal_integer(value, &v))
        return fail(error, "%s: %s = %s: not a whole number; %s takes %s (%s)", where, key, value, key, range, k->help);
      if (static_cast<double>(v) < k->min || static_cast<double>(v) > k->max)
        return fail(error, "%s: %s = %s: out of range; %s takes %s (%s)", where, key, value, key, range, k->help);
      config->*(k->int_field) = static_cast<int>(v);
      return true;
    }
    case KeyType::kReal: {
      double v = 0;
      bool not_finite = false;
      if (!decimal_real(value, &v, &not_finite))
        return fail(error, "%s: %s = %s: %s; %s takes %s (%s)", where, key, value,
                    not_finite ? "not a finite number" : "not a decimal number", key, range, k->help);
      if (v < k->min || v > k->max)
        return fail(error, "%s: %s = %s: out of range; %s takes %s (%s)", where, key, value, key, range, k->help);
      config->*(k->real_field) = v;
      return true;
    }
    case KeyType::kBool: {
      if (std::strcmp(value, "0") != 0 && std::strcmp(value, "1") != 0)
        return fail(error, "%s: %s = %s: %s takes 0 or 1 (%s)", where, key, value, key, k->help);
      config->*(k->int_field) = value[0] == '1' ? 1 : 0;
      return true;
    }
    case KeyType::kChoice: {
      const int index = choice_index(k->choices, value);
      if (index < 0) return fail(error, "%s: %s = %s: %s takes %s", where, key, value, key, range);
      config->*(k->int_field) = index;
      return true;
    }
    case KeyType::kText: {
      const std::size_t n = std::strlen(value);
      char why[200] = "";
      if (static_cast<double>(n) > k->max) {
        // The key's own check says more when it applies (a mission of 65 waypoints).
        if (k->check != nullptr && !k->check(value, why, sizeof why))
          return fail(error, "%s: %s = %.*s...: %s", where, key, kShownValueChars, value, why);
        return fail(error, "%s: %s: value of %zu characters; %s takes %s", where, key, n, key, range);
      }
      for (std::size_t i = 0; i < n; ++i)
        if (value[i] == ' ' || value[i] == '\t')
          return fail(error, "%s: %s = %s: no blanks in a value (%s)", where, key, value, k->help);
      // "key = #x" reads as an empty value (a comment after a blank), so a
      // value that starts with '#' could not be written back in a file
      // (print_config); "key =#x" and "--key #x" are refused for it too.
      if (value[0] == '#')
        return fail(error, "%s: %s = %s: a value cannot start with '#' (in a file, ' #' starts a comment)", where,
                    key, value);
      if (k->check != nullptr && n > 0 && !k->check(value, why, sizeof why))
        return fail(error, "%s: %s = %.*s%s: %s", where, key, kShownValueChars, value,
                    n > kShownValueChars ? "..." : "", why);
      std::memcpy(k->text_field != nullptr ? config->*(k->text_field) : config->*(k->mission_field), value, n + 1);
      return true;
    }
  }
  return fail(error, "%s: %s: bad key table entry", where, key);
}

bool load_defaults(OnboardConfig* config, ConfigError* error) {
  *config = OnboardConfig{};
  for (const KeySpec& k : kKeys)
    if (!set_key(k.name, k.default_text, "default", config, error)) return false;
  return true;
}

bool check_config(const OnboardConfig& config, ConfigError* error) {
  CameraSource source;
  char why[160];
  if (!parse_camera_source(config.camera, &source, why, sizeof why))
    return fail(error, "camera = %s: %s", config.camera, why);
  if (config.run_mode() == Mode::kReplay && source.kind != CameraSourceKind::kFrames)
    return fail(error, "mode = replay needs camera = frames:FOLDER (camera = %s)", config.camera);
  if (config.run_mode() != Mode::kReplay && source.kind == CameraSourceKind::kFrames)
    return fail(error, "camera = %s: a recording is replayed with mode = replay (mode = %s)", config.camera,
                to_string(config.run_mode()));
  if (config.cx_px >= config.width_px)
    return fail(error, "cx = %g: the principal point must lie inside the image (below width = %d px)", config.cx_px,
                config.width_px);
  if (config.cy_px >= config.height_px)
    return fail(error, "cy = %g: the principal point must lie inside the image (below height = %d px)", config.cy_px,
                config.height_px);
  if (config.fx_px == 0 && (config.fy_px != 0))
    return fail(error, "fy = %g without fx: give fx too (or neither, to use fov_diag_deg)", config.fy_px);
  if (config.mission[0] != '\0') {
    if (config.run_mode() != Mode::kFly)
      return fail(error, "mission is flown in mode = fly only (mode = %s)", to_string(config.run_mode()));
    NedPoint points[cap::kMaxMissionWaypoints];
    int count = 0;
    if (!parse_mission(config.mission, points, cap::kMaxMissionWaypoints, &count, why, sizeof why))
      return fail(error, "mission = %.*s: %s", kShownValueChars, config.mission, why);
    for (int i = 0; i < count; ++i) {
      if (-double(points[i].z_m) > config.max_altitude_m)
        return fail(error, "mission: waypoint %d is %g m up (z = %g m NED), above max_altitude_m = %g m", i + 1,
                    -double(points[i].z_m), double(points[i].z_m), config.max_altitude_m);
      // The local NED origin is the autopilot's EKF origin, on the ground
      // where it was set: z > 0 is below it (a waypoint 1 km down was flown at).
      if (points[i].z_m > 0.0f)
        return fail(error,
                    "mission: waypoint %d is %g m below the local origin (z = %g m NED, down); a waypoint has z <= 0 "
                    "m (at or above the origin's altitude, up to max_altitude_m = %g m)",
                    i + 1, double(points[i].z_m), double(points[i].z_m), config.max_altitude_m);
    }
  }
  if (config.commands_csv[0] != '\0' && config.run_mode() != Mode::kReplay)
    return fail(error, "commands_csv is written in mode = replay only (mode = %s)", to_string(config.run_mode()));
  // Recording into the folder being replayed would write over it.
  if (config.record_dir[0] != '\0' && std::strncmp(config.camera, "frames:", 7) == 0 &&
      std::strcmp(config.camera + 7, config.record_dir) == 0)
    return fail(error, "record_dir = %s is the folder camera = %s replays; record into another folder", config.record_dir,
                config.camera);
  return true;
}

void print_key_table(std::FILE* out) {
  std::fprintf(out, "configuration keys (file: `key = value`; command line: --key value, which wins):\n");
  for (const KeySpec& k : kKeys) {
    char range[96];
    range_text(k, range, sizeof range);
    std::fprintf(out, "  %-20s %-31s default %-14s %s\n", k.name, range, k.default_text[0] != '\0' ? k.default_text : "(empty)",
                 k.help);
  }
}

void print_config(const OnboardConfig& config, std::FILE* out) {
  for (const KeySpec& k : kKeys) {
    switch (k.type) {
      case KeyType::kInt:
      case KeyType::kBool: std::fprintf(out, "%s = %d\n", k.name, config.*(k.int_field)); break;
      case KeyType::kReal: std::fprintf(out, "%s = %.10g\n", k.name, config.*(k.real_field)); break;
      case KeyType::kChoice: {
        const int index = config.*(k.int_field);
        const char* p = k.choices;
        for (int i = 0; i < index && p != nullptr; ++i) {
          p = std::strchr(p, '|');
          if (p != nullptr) ++p;
        }
        const char* bar = p != nullptr ? std::strchr(p, '|') : nullptr;
        const int len = p == nullptr ? 0 : bar != nullptr ? static_cast<int>(bar - p) : static_cast<int>(std::strlen(p));
        std::fprintf(out, "%s = %.*s\n", k.name, len, p != nullptr ? p : "");
        break;
      }
      case KeyType::kText:
        std::fprintf(out, "%s = %s\n", k.name, text_value(k, config));
        break;
    }
  }
}

}  // namespace loom::fw::onboard
