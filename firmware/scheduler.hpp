// The cooperative loop: a task table read like a timetable, run in priority
// order once per tick, with ArduPilot AP_Scheduler's accounting (runs,
// min/mean/max time, overruns, slips, skips, load = 1 - spare / period).
//
// Two clocks, so the same code is deterministic in simulation and honest in
// replay: the schedule clock decides when a task is due (a hal::SteppedClock
// stepped by the loop in simulation), the duration timer measures how long a
// task ran (the same SteppedClock in tests, a real monotonic clock in replay).
//
// Out-of-time is counted, never acted upon here: the app reads task_stats()
// and decides the safe reaction (docs/scheduler.md). No heap: the table is
// copied into fixed storage at init().
#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/capacities.hpp"
#include "core/fixed_vector.hpp"
#include "core/span.hpp"
#include "hal/clock.hpp"

namespace loom::fw {

// A plain function pointer and its context: no std::function, no capture.
using TaskFunction = void (*)(void* context);

// One row of the task table. Declare tables as a constexpr array with the
// column line on top, sorted by priority:
//
//   constexpr Task kTasks[] = {
//     // function       context  name       rate_hz  budget_us  priority
//     {&camera_task,     &app,    "camera",  30.0,    2000,      0},
//     {&detector_task,   &app,    "detect",  30.0,    25000,     1},
//   };
struct Task {
  TaskFunction function;
  void* context;
  const char* name;
  double rate_hz;          // how often it is due; interval_us = round(1e6 / rate_hz)
  std::int64_t budget_us;  // the promised longest run; a longer run is an overrun
  std::uint8_t priority;   // lower runs first within a tick
  // First due this long after the first tick (0 .. interval): a task at
  // half the camera rate with phase_us of one camera period runs on the
  // frames its twin at phase 0 leaves free (firmware/task_table.hpp).
  std::int64_t phase_us = 0;
};

// Why a table was refused; kOk when it was accepted.
enum class TableError : std::uint8_t {
  kOk,
  kEmpty,                // no rows
  kTooManyTasks,         // more rows than cap::kMaxTasks
  kNullFunction,
  kNullName,
  kBadRate,              // rate_hz not in (0, 1e6]: the interval must be at least 1 us
  kPeriodTooLong,        // rate_hz below kMinTaskRate_hz: the interval would not fit the grid's int64 us
  kBadBudget,            // budget_us <= 0
  kNotSortedByPriority,  // a row has a lower priority number than the one above it
  kBadPhase,             // phase_us outside [0, interval)
};

const char* to_string(TableError error);

struct TableCheck {
  TableError error = TableError::kOk;
  int task_index = -1;  // the first offending row, -1 for whole-table errors
  constexpr bool ok() const { return error == TableError::kOk; }
};

inline constexpr double kMaxTaskRate_hz = 1e6;
// The slowest task: one run per 1000 s. Its interval (1e9 us) and the due
// times on its grid stay far inside int64 microseconds; a slower rate (say
// 1e-300 Hz from a mistyped frame rate) is refused at init rather than
// rounded into an overflow (docs/scheduler.md).
inline constexpr double kMinTaskRate_hz = 1e-3;

// constexpr so a table can be checked at compile time:
//   static_assert(loom::fw::check_table(kTasks, std::size(kTasks)).ok());
constexpr TableCheck check_table(const Task* tasks, std::size_t count) {
  if (count == 0) return {TableError::kEmpty, -1};
  if (count > static_cast<std::size_t>(cap::kMaxTasks)) return {TableError::kTooManyTasks, -1};
  for (std::size_t i = 0; i < count; ++i) {
    const Task& t = tasks[i];
    const int row = static_cast<int>(i);
    if (t.function == nullptr) return {TableError::kNullFunction, row};
    if (t.name == nullptr) return {TableError::kNullName, row};
    // Written so that NaN fails too.
    if (!(t.rate_hz > 0.0 && t.rate_hz <= kMaxTaskRate_hz)) return {TableError::kBadRate, row};
    if (t.rate_hz < kMinTaskRate_hz) return {TableError::kPeriodTooLong, row};
    if (t.budget_us <= 0) return {TableError::kBadBudget, row};
    if (t.phase_us < 0 || static_cast<double>(t.phase_us) >= 1e6 / t.rate_hz) return {TableError::kBadPhase, row};
    if (i > 0 && t.priority < tasks[i - 1].priority) return {TableError::kNotSortedByPriority, row};
  }
  return {};
}

// Per-task accounting since init() (definitions in docs/scheduler.md).
struct TaskStats {
  std::uint32_t runs = 0;
  std::uint32_t overruns = 0;   // runs longer than budget_us
  std::uint32_t slips = 0;      // runs that started >= 2 intervals after they were due
  std::uint32_t skips = 0;      // ticks in which the task was due but its budget did not fit
  std::int64_t min_time_us = 0; // 0 until the first run
  std::int64_t max_time_us = 0;
  std::int64_t total_time_us = 0;
  std::int64_t last_time_us = 0;
  std::int64_t max_late_us = 0; // longest wait between being due and starting
  std::int64_t mean_time_us() const { return runs > 0 ? total_time_us / runs : 0; }
};

// Loop accounting over a span of ticks: since init() or since reset_window().
struct LoopStats {
  std::uint64_t ticks = 0;
  std::uint32_t tick_overruns = 0;   // ticks whose work took longer than tick_budget_us
  std::int64_t period_us = 0;        // sum of tick_budget_us
  std::int64_t spare_us = 0;         // sum of max(0, tick_budget_us - tick time)
  std::int64_t max_tick_time_us = 0;
  // 1 - spare / period, in [0, 1]; 0 before the first tick.
  double load() const {
    return period_us > 0 ? 1.0 - static_cast<double>(spare_us) / static_cast<double>(period_us) : 0.0;
  }
};

// Sees each task run, just inside the duration timer's readings: a host
// tool's instruction counter (loom_sim budget-check, docs/timing-budget.md,
// "Instruction budgets") or a profiler. The firmware never installs one;
// the hook keeps tool-specific headers (valgrind's) out of firmware/.
class TaskRunObserver {
 public:
  virtual ~TaskRunObserver() = default;
  virtual void before_task(std::size_t task_index, const char* task_name) = 0;
  virtual void after_task(std::size_t task_index, const char* task_name) = 0;
};

// What one tick did.
struct TickResult {
  int tasks_run = 0;
  int tasks_skipped = 0;
  std::int64_t tick_time_us = 0;
};

class Scheduler {
 public:
  Scheduler(const hal::Clock& schedule_clock, const hal::Clock& duration_timer)
      : schedule_clock_(schedule_clock), duration_timer_(duration_timer) {}
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  // Checks and copies the table and clears every statistic. On error the
  // scheduler holds no table and tick() does nothing. due_tolerance_us: a
  // task counts as due this long before its grid time, so that a loop
  // ticking once per camera frame, whose ticks come a microsecond early or
  // late against the grid (a 33,333 us period against a 66,667 us interval),
  // keeps every task on its own frames; the camera loop passes half a frame
  // period (DetectionApp::init), 0 keeps the exact grid.
  TableCheck init(Span<const Task> table, std::int64_t due_tolerance_us = 0);
  template <std::size_t N>
  TableCheck init(const Task (&table)[N], std::int64_t due_tolerance_us = 0) {
    return init(Span<const Task>(table, N), due_tolerance_us);
  }

  // Runs the tasks that are due, in table (= priority) order, within
  // tick_budget_us of duration-timer time. Every task is due at the first tick.
  TickResult tick(std::int64_t tick_budget_us);
  // The same, but a task is skipped only when it does not fit in
  // skip_budget_us; load and tick overruns still count against
  // tick_budget_us. A host replay uses it so that every frame is processed
  // while the report stays honest about the real period.
  TickResult tick(std::int64_t tick_budget_us, std::int64_t skip_budget_us);

  bool initialised() const { return !tasks_.empty(); }
  std::size_t task_count() const { return tasks_.size(); }
  const Task& task(std::size_t i) const { return tasks_[i]; }
  const TaskStats& task_stats(std::size_t i) const { return stats_[i]; }
  std::int64_t task_interval_us(std::size_t i) const { return interval_us_[i]; }
  // Row of the task with this name, -1 when there is none.
  int find_task(const char* name) const;

  const LoopStats& loop_stats() const { return lifetime_; }    // since init()
  const LoopStats& window_stats() const { return window_; }    // since reset_window()
  void reset_window() { window_ = LoopStats{}; }
  // Null (the default): no observer. Not owned; must outlive the ticks.
  void set_task_observer(TaskRunObserver* observer) { observer_ = observer; }

 private:
  void run_task(std::size_t i, std::int64_t late_us);

  const hal::Clock& schedule_clock_;
  const hal::Clock& duration_timer_;
  FixedVector<Task, cap::kMaxTasks> tasks_;
  TaskStats stats_[cap::kMaxTasks];
  std::int64_t interval_us_[cap::kMaxTasks] = {};
  std::int64_t next_due_us_[cap::kMaxTasks] = {};
  std::int64_t due_tolerance_us_ = 0;
  bool started_ = false;
  LoopStats lifetime_;
  LoopStats window_;
  TaskRunObserver* observer_ = nullptr;
};

}  // namespace loom::fw
