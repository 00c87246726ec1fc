// The module's timetable: one const row per task, read like ArduCopter's
// scheduler_tasks[] (docs/scheduler.md). The loop ticks once per camera
// period; a task runs every frames_per_run-th frame, on the frames whose
// index modulo frames_per_run is its phase, so that two heavy tasks at half
// the camera rate can take turns; its budget is the longest run it promises
// (docs/timing-budget.md explains each figure), and within a tick lower
// priority numbers run first. Each board has its own table
// (firmware/board_profiles.hpp); check_timetable() proves that every frame's
// due budgets, with the scheduler's own cost and a stated margin, fit the
// camera period (ArduPilot's AP_Scheduler compares the same sum with its loop
// period).
//
// The frame flows down the table in one tick: capture fills a pool slot,
// the first perception task due takes it over (its health assessed), detect
// measures the size expansion (seed 000, Algorithm 1), motion finds moving
// obstacles (seed 001, III.1), track keeps them (seed 001, III.2), plan runs
// the execution loop of seed 001 III.3 (Algorithm 2) on the obstacles'
// predictions, decide commands the autopilot, log hands the frame's results
// to the sink and frees the slot.
#pragma once
#include <cstddef>
#include <cstdint>
#include <iterator>

namespace loom::fw {

enum class TaskId : std::uint8_t { kCapture, kDetect, kMotion, kTrack, kPlan, kDecide, kLog };
inline constexpr std::size_t kTaskIdCount = 7;

struct TaskRow {
  TaskId id;
  const char* name;
  int frames_per_run;      // 1: every camera frame
  int phase_frames;        // runs on frames whose index % frames_per_run is this (0 .. frames_per_run - 1)
  std::int64_t budget_us;  // a longer run is an overrun (counted, docs/scheduler.md)
  std::uint8_t priority;
};

// What the fit test keeps free of every frame: a share of the period for
// what the table does not see (the kernel, the camera driver's interrupt,
// the autopilot link's reads between ticks, jitter of the frame's arrival)
// and the scheduler's own bookkeeping per tick (one clock reading per task
// and the statistics: a few hundred instructions, rounded up to 100 us so
// that the figure holds on the slowest board, docs/timing-budget.md).
inline constexpr double kTimetableMargin = 0.10;  // fraction of the camera period
inline constexpr std::int64_t kSchedulerOverhead_us = 100;
// The longest cycle of frames the fit test walks (the least common multiple
// of the rows' frames_per_run); a longer one is refused rather than walked.
inline constexpr int kMaxTimetableCycle_frames = 120;

// Why the timetable was refused at start-up; kOk when accepted.
enum class TimetableError : std::uint8_t {
  kOk,
  kWrongTaskCount,
  kTaskMissing,
  kTaskTwice,
  kBadFramesPerRun,
  kBadPhase,
  kBadBudget,
  kBadCameraRate,
  kCycleTooLong,
  kOverPeriod,
};

// What the fit test found: the error, and for kOverPeriod the frame of the
// cycle whose due budgets are largest, their sum and what a frame allows.
struct TimetableCheck {
  TimetableError error = TimetableError::kOk;
  int worst_frame = 0;                 // index in the cycle of the fullest frame
  std::int64_t worst_frame_us = 0;     // its due budgets plus kSchedulerOverhead_us
  std::int64_t frame_allowance_us = 0; // the camera period less kTimetableMargin of it
  int cycle_frames = 0;                // the least common multiple of the rows' frames_per_run
  constexpr bool ok() const { return error == TimetableError::kOk; }
};

// Whether the row's task runs on frame `frame` of the cycle.
constexpr bool due_on_frame(const TaskRow& row, std::int64_t frame) {
  return frame % row.frames_per_run == row.phase_frames;
}

constexpr std::int64_t greatest_common_divisor(std::int64_t a, std::int64_t b) {
  while (b != 0) {
    const std::int64_t r = a % b;
    a = b;
    b = r;
  }
  return a;
}

// Every task exactly once, each rate at most one run a frame, each phase
// inside its cycle, and every frame's due budgets (with the scheduler's
// overhead) inside the camera period less the margin. The scheduler checks
// the rest (names, priority order) when it takes the table.
constexpr TimetableCheck check_timetable(const TaskRow* rows, std::size_t count, double camera_rate_hz) {
  TimetableCheck c;
  if (count != kTaskIdCount) return {TimetableError::kWrongTaskCount};
  bool seen[kTaskIdCount] = {};
  std::int64_t cycle = 1;
  for (std::size_t i = 0; i < count; ++i) {
    const auto id = static_cast<std::size_t>(rows[i].id);
    if (id >= kTaskIdCount) return {TimetableError::kTaskMissing};
    if (seen[id]) return {TimetableError::kTaskTwice};
    seen[id] = true;
    if (rows[i].frames_per_run < 1 || rows[i].frames_per_run > kMaxTimetableCycle_frames)
      return {TimetableError::kBadFramesPerRun};
    if (rows[i].phase_frames < 0 || rows[i].phase_frames >= rows[i].frames_per_run) return {TimetableError::kBadPhase};
    if (rows[i].budget_us <= 0) return {TimetableError::kBadBudget};
    cycle = cycle / greatest_common_divisor(cycle, rows[i].frames_per_run) * rows[i].frames_per_run;
    if (cycle > kMaxTimetableCycle_frames) return {TimetableError::kCycleTooLong};
  }
  // Written so that NaN fails too; 1 to 1000 Hz is every camera there is.
  if (!(camera_rate_hz >= 1.0 && camera_rate_hz <= 1000.0)) return {TimetableError::kBadCameraRate};
  const double period_us = 1e6 / camera_rate_hz;
  c.frame_allowance_us = static_cast<std::int64_t>(period_us * (1.0 - kTimetableMargin));
  c.cycle_frames = static_cast<int>(cycle);
  for (std::int64_t frame = 0; frame < cycle; ++frame) {
    std::int64_t sum = kSchedulerOverhead_us;
    for (std::size_t i = 0; i < count; ++i)
      if (due_on_frame(rows[i], frame)) sum += rows[i].budget_us;
    if (sum > c.worst_frame_us) {
      c.worst_frame_us = sum;
      c.worst_frame = static_cast<int>(frame);
    }
  }
  if (c.worst_frame_us > c.frame_allowance_us) c.error = TimetableError::kOverPeriod;
  return c;
}

const char* to_string(TimetableError error);

// The row of a task in a table that passed check_timetable (every task has one).
constexpr const TaskRow& task_row(const TaskRow* rows, std::size_t count, TaskId id) {
  std::size_t i = 0;
  while (i + 1 < count && rows[i].id != id) ++i;
  return rows[i];
}

}  // namespace loom::fw
