// The module's timetable: one const row per task, read like ArduCopter's
// scheduler_tasks[] (docs/scheduler.md). The loop ticks once per camera
// period; a task's rate is the camera rate divided by frames_per_run, its
// budget is the longest run it promises (docs/timing-budget.md explains
// each figure), and within a tick lower priority numbers run first.
//
// The frame flows down the table in one tick: capture fills a pool slot,
// detect measures the size expansion (seed 000, Algorithm 1), motion finds
// moving obstacles (seed 001, III.1), track keeps them (seed 001, III.2),
// plan runs the execution loop of seed 001 III.3 (Algorithm 2) on the
// obstacles' predictions, decide commands the autopilot, log hands the frame's results to the sink
// and frees the slot.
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
  std::int64_t budget_us;  // a longer run is an overrun (counted, docs/scheduler.md)
  std::uint8_t priority;
};

// clang-format off
inline constexpr TaskRow kTaskTable[] = {
  // task              name       frames_per_run  budget_us  priority
  {TaskId::kCapture,   "capture", 1,               4000,     0},  // read one frame into a pool slot
  {TaskId::kDetect,    "detect",  1,              30000,     1},  // describe, match, measure
  {TaskId::kMotion,    "motion",  1,              12000,     2},  // corners, LK, homography, B image, clusters
  {TaskId::kTrack,     "track",   1,               1000,     3},  // Kalman tracks, association, the obstacle list
  // plan: 10 Hz (every 3rd frame at 30 Hz), the execution loop's own tick
  // (ExecutionConfig::command_latency_s = 0.1 s). 10 ms: one third of a
  // camera period, spread over the two frames it skips; the planner is
  // anytime, its TreeExpand budget is this budget in edge simulations
  // (PlanningConfig::edge_cost_us, docs/timing-budget.md).
  {TaskId::kPlan,      "plan",    3,              10000,     4},
  {TaskId::kDecide,    "decide",  1,                500,     5},  // one command or velocity setpoint
  {TaskId::kLog,       "log",     1,               8000,     6},  // host sinks write CSV rows and pictures
};
// clang-format on
inline constexpr std::size_t kTaskCount = std::size(kTaskTable);

// Why the timetable was refused at start-up; kOk when accepted.
enum class TimetableError : std::uint8_t { kOk, kWrongTaskCount, kTaskMissing, kTaskTwice, kBadFramesPerRun };

// Every task exactly once, each rate at most one run a frame. The scheduler
// checks the rest (names, budgets, priority order) when it takes the table.
constexpr TimetableError check_timetable(const TaskRow* rows, std::size_t count) {
  if (count != kTaskIdCount) return TimetableError::kWrongTaskCount;
  bool seen[kTaskIdCount] = {};
  for (std::size_t i = 0; i < count; ++i) {
    const auto id = static_cast<std::size_t>(rows[i].id);
    if (id >= kTaskIdCount) return TimetableError::kTaskMissing;
    if (seen[id]) return TimetableError::kTaskTwice;
    seen[id] = true;
    if (rows[i].frames_per_run < 1) return TimetableError::kBadFramesPerRun;
  }
  return TimetableError::kOk;
}
static_assert(check_timetable(kTaskTable, kTaskCount) == TimetableError::kOk, "the task table is malformed");

const char* to_string(TimetableError error);

// The row of a task (every task has one: check_timetable).
constexpr const TaskRow& task_row(TaskId id) {
  std::size_t i = 0;
  while (i + 1 < kTaskCount && kTaskTable[i].id != id) ++i;
  return kTaskTable[i];
}

// Sum of the budgets of the tasks due every frame: what one tick promises.
constexpr std::int64_t per_frame_budget_us(const TaskRow* rows, std::size_t count) {
  std::int64_t sum = 0;
  for (std::size_t i = 0; i < count; ++i)
    if (rows[i].frames_per_run == 1) sum += rows[i].budget_us;
  return sum;
}

}  // namespace loom::fw
