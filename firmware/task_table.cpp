// See task_table.hpp.
#include "firmware/task_table.hpp"

namespace loom::fw {

const char* to_string(TimetableError error) {
  switch (error) {
    case TimetableError::kOk: return "ok";
    case TimetableError::kWrongTaskCount: return "task table: not one row per task";
    case TimetableError::kTaskMissing: return "task table: a row names no known task";
    case TimetableError::kTaskTwice: return "task table: a task has two rows";
    case TimetableError::kBadFramesPerRun: return "task table: frames_per_run below 1";
  }
  return "task table: unknown error";
}

}  // namespace loom::fw
