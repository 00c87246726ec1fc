// See task_table.hpp.
#include "firmware/task_table.hpp"

namespace loom::fw {

const char* to_string(TimetableError error) {
  switch (error) {
    case TimetableError::kOk: return "ok";
    case TimetableError::kWrongTaskCount: return "task table: not one row per task";
    case TimetableError::kTaskMissing: return "task table: a row names no known task";
    case TimetableError::kTaskTwice: return "task table: a task has two rows";
    case TimetableError::kBadFramesPerRun: return "task table: frames_per_run outside 1 .. kMaxTimetableCycle_frames";
    case TimetableError::kBadPhase: return "task table: phase_frames outside 0 .. frames_per_run - 1";
    case TimetableError::kBadBudget: return "task table: a budget_us is not above 0";
    case TimetableError::kBadCameraRate: return "task table: camera rate outside 1 .. 1000 Hz";
    case TimetableError::kCycleTooLong: return "task table: its cycle of frames is longer than kMaxTimetableCycle_frames";
    case TimetableError::kOverPeriod:
      return "task table: a frame's due budgets and the scheduler's overhead exceed the camera period less the margin";
  }
  return "task table: unknown error";
}

}  // namespace loom::fw
