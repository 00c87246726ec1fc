// The boards Loom runs on, each with its camera mode, its sustained
// instructions per second (and where that figure comes from) and its own
// timetable (firmware/task_table.hpp), checked at compile time below and at
// start-up against the camera rate actually configured. A profile is chosen
// with loom_flight's `board` key and loom_sim budget-check's --profile
// (docs/timing-budget.md, "Board profiles").
//
// Why the tables differ: on a Raspberry Pi 4 the two perception methods
// cannot both run on every frame of a 30 Hz camera (detect and motion are
// each about 20 ms of the A72's time), so each runs at 15 Hz and they take
// turns (phases 0 and 1). 15 Hz per method is the rate every closed-loop
// simulation flies (host_sim/scenarios: 15 Hz cameras, the workstation's
// table), so what was measured there is what the board runs. A Pi 5 has the
// time for both on every frame.
#pragma once
#include <cstddef>
#include <cstring>
#include <iterator>

#include "firmware/task_table.hpp"

namespace loom::fw {

enum class BoardId : std::uint8_t { kWorkstation, kPi4, kPi5, kJetsonOrinNano };

struct BoardProfile {
  BoardId id;
  const char* name;   // the key's value: loom_flight `board`, budget-check --profile
  const char* board;  // what it is
  int width_px;       // the camera mode the timetable was written for
  int height_px;
  double camera_rate_hz;
  // Sustained instructions per second for this module's mix (OpenCV
  // kernels, matching, pointer-heavy planning): the clock times an assumed
  // instructions per clock; `instructions_source` says which. budget-check
  // turns each budget_us into instructions with it. 0: not an instruction
  // target (the workstation: its budgets are its own measured times).
  double instructions_per_s;
  const char* instructions_source;
  // One TreeExpand edge simulation with its constraint check on this board
  // (us): the plan task's edge budget is its time budget over this
  // (DetectionApp::plan_edge_budget). A board's figure is the measured
  // instructions per edge over instructions_per_s.
  float plan_edge_cost_us;
  const TaskRow* rows;
  std::size_t row_count;
};

// clang-format off
// The development host, where the host simulations (15 Hz cameras), the
// replays and loom_flight's end-to-end tests run: every task on every frame
// at 15 Hz; budgets with the room a loaded shared host needs (detect's is
// what the fault monitor's overrun symptom is measured against in those
// tests). Not an instruction target: at 30 Hz it does not fit, and start-up
// says so instead of refusing (DetectionApp::init).
inline constexpr TaskRow kWorkstationTable[] = {
  // task              name       frames_per_run  phase  budget_us  priority
  {TaskId::kCapture,   "capture", 1,              0,      1000,     0},  // read one frame into a pool slot
  {TaskId::kDetect,    "detect",  1,              0,     30000,     1},  // describe, match, measure
  {TaskId::kMotion,    "motion",  1,              0,     12000,     2},  // corners, LK, homography, B image, clusters
  {TaskId::kTrack,     "track",   1,              0,      1000,     3},  // Kalman tracks, association, the obstacle list
  // plan: 5 Hz at 15 Hz (10 Hz at 30 Hz), the execution loop's own tick
  // (ExecutionConfig::command_latency_s, set at init to the plan period).
  // The planner is anytime: its TreeExpand budget is this budget in edge
  // simulations (BoardProfile::plan_edge_cost_us).
  {TaskId::kPlan,      "plan",    3,              0,     10000,     4},
  {TaskId::kDecide,    "decide",  1,              0,       500,     5},  // one command or velocity setpoint
  {TaskId::kLog,       "log",     1,              0,      4000,     6},  // host sinks write CSV rows and pictures
};

// Raspberry Pi 4 at 320x240 and 30 Hz: detect and motion at 15 Hz, taking turns.
inline constexpr TaskRow kPi4Table[] = {
  // task              name       frames_per_run  phase  budget_us  priority
  {TaskId::kCapture,   "capture", 1,              0,      1000,     0},
  {TaskId::kDetect,    "detect",  2,              0,     20000,     1},
  {TaskId::kMotion,    "motion",  2,              1,     20000,     2},
  {TaskId::kTrack,     "track",   1,              0,      1000,     3},
  {TaskId::kPlan,      "plan",    3,              0,      6000,     4},
  {TaskId::kDecide,    "decide",  1,              0,       500,     5},
  {TaskId::kLog,       "log",     1,              0,      1000,     6},  // a telemetry row; a board draws no pictures
};

// Raspberry Pi 5 at 640x480 and 30 Hz: both methods on every frame.
inline constexpr TaskRow kPi5Table[] = {
  // task              name       frames_per_run  phase  budget_us  priority
  {TaskId::kCapture,   "capture", 1,              0,       500,     0},
  {TaskId::kDetect,    "detect",  1,              0,     10000,     1},
  {TaskId::kMotion,    "motion",  1,              0,     10000,     2},
  {TaskId::kTrack,     "track",   1,              0,       500,     3},
  {TaskId::kPlan,      "plan",    3,              0,      4000,     4},
  {TaskId::kDecide,    "decide",  1,              0,       300,     5},
  {TaskId::kLog,       "log",     1,              0,       500,     6},
};

// A Jetson Orin Nano's CPU at 640x480 and 30 Hz: the Pi 4's shape, at its rate.
inline constexpr TaskRow kJetsonOrinNanoTable[] = {
  // task              name       frames_per_run  phase  budget_us  priority
  {TaskId::kCapture,   "capture", 1,              0,       700,     0},
  {TaskId::kDetect,    "detect",  2,              0,     14000,     1},
  {TaskId::kMotion,    "motion",  2,              1,     14000,     2},
  {TaskId::kTrack,     "track",   1,              0,       700,     3},
  {TaskId::kPlan,      "plan",    3,              0,      5000,     4},
  {TaskId::kDecide,    "decide",  1,              0,       400,     5},
  {TaskId::kLog,       "log",     1,              0,       700,     6},
};

inline constexpr BoardProfile kBoardProfiles[] = {
  {BoardId::kWorkstation, "workstation", "the x86-64 development host (host simulations and replays)",
   320, 240, 15.0, 0.0, "not an instruction target: its budgets are its own measured times",
   40.0f, kWorkstationTable, std::size(kWorkstationTable)},
  {BoardId::kPi4, "pi4", "Raspberry Pi 4 (Cortex-A72, 1.5 GHz)",
   320, 240, 30.0, 1.5e9, "1.5 GHz x 1.0 instructions per clock (assumed; the A72 decodes at most 3)",
   20.0f, kPi4Table, std::size(kPi4Table)},
  {BoardId::kPi5, "pi5", "Raspberry Pi 5 (Cortex-A76, 2.4 GHz)",
   640, 480, 30.0, 3.6e9, "2.4 GHz x 1.5 instructions per clock (assumed; the A76 decodes at most 4)",
   8.0f, kPi5Table, std::size(kPi5Table)},
  {BoardId::kJetsonOrinNano, "jetson_orin_nano", "NVIDIA Jetson Orin Nano CPU (Cortex-A78AE, 1.5 GHz)",
   640, 480, 30.0, 2.25e9, "1.5 GHz x 1.5 instructions per clock (assumed; the A78 decodes at most 4)",
   13.0f, kJetsonOrinNanoTable, std::size(kJetsonOrinNanoTable)},
};
// clang-format on
inline constexpr std::size_t kBoardProfileCount = std::size(kBoardProfiles);

constexpr bool all_profiles_fit() {
  for (const BoardProfile& p : kBoardProfiles)
    if (!check_timetable(p.rows, p.row_count, p.camera_rate_hz).ok()) return false;
  return true;
}
// kBoardProfiles[i] is BoardId i, and kBoardProfileChoices names them in
// that order (loom_flight's `board` key stores the word's index).
constexpr bool profiles_in_id_order() {
  for (std::size_t i = 0; i < kBoardProfileCount; ++i)
    if (static_cast<std::size_t>(kBoardProfiles[i].id) != i) return false;
  return true;
}
static_assert(profiles_in_id_order(), "kBoardProfiles must be in BoardId order");
static_assert(all_profiles_fit(), "a board's timetable does not fit its camera period (check_timetable)");

constexpr const BoardProfile& board_profile(BoardId id) {
  std::size_t i = 0;
  while (i + 1 < kBoardProfileCount && kBoardProfiles[i].id != id) ++i;
  return kBoardProfiles[i];
}

// The profile with this name, null when there is none.
inline const BoardProfile* find_board_profile(const char* name) {
  if (name == nullptr) return nullptr;
  for (const BoardProfile& p : kBoardProfiles)
    if (std::strcmp(p.name, name) == 0) return &p;
  return nullptr;
}

// The names, "workstation|pi4|...", for messages and key tables.
inline constexpr const char* kBoardProfileChoices = "workstation|pi4|pi5|jetson_orin_nano";

}  // namespace loom::fw
