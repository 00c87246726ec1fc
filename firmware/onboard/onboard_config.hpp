// loom_flight's configuration (docs/onboard.md, "Configuration keys"): one
// table of keys (name, type, range, units, default, help) that serves the
// configuration file (`key = value` lines, `#` comments) and the command
// line's `--key value` overrides alike. Parsing is strict: the whole token,
// finite, in range; an unknown key is refused with the nearest valid name;
// every message names the key, where it came from (file:line or the command
// line) and the allowed range in units. No heap: fixed text fields and a
// fixed line buffer.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "algo/common/capacities.hpp"
#include "core/span.hpp"
#include "firmware/app_config.hpp"
#include "firmware/onboard/mission_text.hpp"
#include "hal/autopilot_mavlink/autopilot_kind.hpp"

namespace loom::fw::onboard {

// Choice keys store the index of the chosen word; these enums follow the
// order of the words in the table.
enum class Mode : std::uint8_t { kFly, kAdvisory, kReplay };
using hal::autopilot_mavlink::AutopilotKind;  // the `autopilot` key's words are its names, in its order
const char* to_string(Mode mode);

inline constexpr std::size_t kMaxTextChars = 256;        // a text value (path, URL), with its '\0'
// The mission key's own capacity: cap::kMaxMissionWaypoints waypoints of
// the widest form accepted (mission_text.hpp: kMaxWaypointChars) and the
// ';' after each.
inline constexpr std::size_t kMaxMissionChars =
    static_cast<std::size_t>(cap::kMaxMissionWaypoints) * (kMaxWaypointChars + 1);  // the last ';' is the '\0'
// A configuration file line, with its '\n': the longest mission and room for a comment.
inline constexpr std::size_t kMaxConfigLineChars = kMaxMissionChars + 256;
inline constexpr std::size_t kMaxConfigKeys = 40;
inline constexpr long kMaxConfigFileBytes = 256 * 1024;  // a configuration file, comments included

// Every field is set from the table's defaults (load_defaults); the
// initialisers here only make an unloaded struct well defined.
struct OnboardConfig {
  int mode = 0;
  char camera[kMaxTextChars] = "";
  int width_px = 0;
  int height_px = 0;
  double fps_hz = 0;
  double fov_diag_deg = 0;  // diagonal
  double fx_px = 0, fy_px = 0, cx_px = 0, cy_px = 0;  // 0: from fov_diag_deg (fx), fx (fy), the centre (cx, cy)
  char link[kMaxTextChars] = "";
  int autopilot = 0;
  int board = 0;  // BoardId: the `board` key's words are kBoardProfileChoices, in BoardId's order
  double safety_margin_m = 0;
  double cruise_speed_mps = 0;
  double max_altitude_m = 0;
  double hold_s = 0;
  double state_timeout_s = 0;
  double camera_timeout_s = 0;  // stream: how long start-up waits for the sender to serve the socket
  double max_detection_age_s = 0;
  int motion = 0;
  char commands_csv[kMaxTextChars] = "";
  char record_dir[kMaxTextChars] = "";  // record mode: the folder the flight is recorded into; empty: off
  char mission[kMaxMissionChars] = "";  // fly: "x,y,z;x,y,z" in the autopilot's local NED frame (m); empty: the hold
  char policy[kMaxTextChars] = "";   // the decision policy's name (parse_decision_policy)
  double test_px4_prestream_s = 0;   // test only: PX4 setpoints streamed before OFFBOARD is requested
  // Whom Loom listens to, and who may enable it (docs/autopilot.md, "Mode authority").
  int autopilot_system_id = 0;
  int autopilot_component_id = 0;
  int gcs_system_id = 0;
  int rc_enable_channel = 0;         // 0: no enable switch
  double handover_after_s = 0;       // no valid state this long: the autopilot's hold
  // MAVLink 2 signing (docs/mavlink.md, "Signing").
  char signing_key_file[kMaxTextChars] = "";
  int signing_link_id = 0;
  int signing_allow_unsigned = 0;

  Mode run_mode() const { return static_cast<Mode>(mode); }
  AutopilotKind autopilot_kind() const { return static_cast<AutopilotKind>(autopilot); }
};

enum class KeyType : std::uint8_t { kInt, kReal, kBool, kChoice, kText };

// A text key's own syntax check (camera source, link URL); false with the
// reason written into `why`.
using TextCheck = bool (*)(const char* value, char* why, std::size_t why_size);

struct KeySpec {
  const char* name;
  KeyType type;
  double min;  // kInt, kReal: the closed range; kText: 0
  double max;  // kText: the longest value in characters
  const char* units;
  const char* default_text;
  const char* choices;  // kChoice: "a|b|c"
  const char* help;
  int OnboardConfig::*int_field;        // kInt, kBool, kChoice
  double OnboardConfig::*real_field;    // kReal
  char (OnboardConfig::*text_field)[kMaxTextChars];  // kText
  TextCheck check;                      // kText, may be null
  char (OnboardConfig::*mission_field)[kMaxMissionChars] = nullptr;  // kText with its own capacity, else null
};

// A text key's value in `config` (text_field or mission_field).
const char* text_value(const KeySpec& key, const OnboardConfig& config);

struct ConfigError {
  char message[768] = "";
};

Span<const KeySpec> config_keys();
const KeySpec* find_key(const char* name);
// The table's key with the smallest edit distance to `name` (never null).
const char* nearest_key(const char* name);

// Every key from its default text, through the same parser as a file.
bool load_defaults(OnboardConfig* config, ConfigError* error);
// One `key = value`; `where` is "FILE:LINE" or "command line" for messages.
bool set_key(const char* key, const char* value, const char* where, OnboardConfig* config, ConfigError* error);
// `key = value` lines; `source_name` names them in messages. A key given
// twice is refused (both lines named).
bool parse_config_text(const char* text, const char* source_name, OnboardConfig* config, ConfigError* error);
bool parse_config_file(const char* path, OnboardConfig* config, ConfigError* error);

// The command line: --config FILE, --self-test, --help, then `--key value`
// overrides that win over the file whatever their position. Each option at
// most once (a second --fps or --config is refused, naming both values);
// --self-test takes no other option but --help.
struct CommandLine {
  bool self_test = false;
  bool help = false;
  const char* config_path = nullptr;
};
bool load_configuration(int argc, char** argv, OnboardConfig* config, CommandLine* command_line, ConfigError* error);

// The `mission` key's text: parse_mission, mission_text.hpp.

// Checks across keys (the replay camera, the principal point inside the image,
// the mission in fly mode, no waypoint above max_altitude_m nor below the
// local origin: z > 0 m NED).
bool check_config(const OnboardConfig& config, ConfigError* error);
// The firmware app's configuration for this board configuration.
AppConfig to_app_config(const OnboardConfig& config);
// The camera's intrinsics as the app and OBSTACLE_DISTANCE see them: the
// calibrated fx/fy/cx/cy when fx is given, else square pixels from the
// field of view and the image centre (as DetectionApp::init does).
PinholeIntrinsics camera_intrinsics(const OnboardConfig& config);
// The diagonal field of view the detector's ROI is sized from: from fx
// when given, otherwise fov_diag_deg.
double diagonal_fov_deg(const OnboardConfig& config);

// The key table as text (for --help and docs/onboard.md).
void print_key_table(std::FILE* out);
// The values in effect, one `key = value` line each (a valid file;
// printed at start-up into the flight's log).
void print_config(const OnboardConfig& config, std::FILE* out);

}  // namespace loom::fw::onboard
