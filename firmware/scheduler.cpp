// The cooperative loop's bookkeeping (see scheduler.hpp, docs/scheduler.md).
//
// Departs from AP_Scheduler in two places, both for replay: due times are
// absolute schedule-clock times on a fixed grid (t0 + k * interval) rather
// than tick counts, so a loop whose period does not divide a task's interval
// still runs it at its rate without drift; and a task that fell more than an
// interval behind resumes on the grid instead of running back-to-back to
// catch up (the missed runs show as skips and a slip, not as a burst).
#include "firmware/scheduler.hpp"

#include <cmath>
#include <cstring>
#include <initializer_list>

namespace loom::fw {

const char* to_string(TableError error) {
  switch (error) {
    case TableError::kOk: return "ok";
    case TableError::kEmpty: return "task table is empty";
    case TableError::kTooManyTasks: return "task table has more rows than cap::kMaxTasks";
    case TableError::kNullFunction: return "task function is null";
    case TableError::kNullName: return "task name is null";
    case TableError::kBadRate: return "task rate_hz must be > 0 and <= 1e6";
    case TableError::kPeriodTooLong: return "task rate_hz must be >= 1e-3 (a period of at most 1000 s)";
    case TableError::kBadBudget: return "task budget_us must be > 0";
    case TableError::kNotSortedByPriority: return "task table is not sorted by priority (lower first)";
    case TableError::kBadPhase: return "task phase_us must be >= 0 and below its interval";
  }
  return "?";
}

TableCheck Scheduler::init(Span<const Task> table, std::int64_t due_tolerance_us) {
  tasks_.clear();
  due_tolerance_us_ = due_tolerance_us > 0 ? due_tolerance_us : 0;
  started_ = false;
  lifetime_ = LoopStats{};
  window_ = LoopStats{};
  const TableCheck check = check_table(table.data(), table.size());
  if (!check.ok()) return check;
  for (std::size_t i = 0; i < table.size(); ++i) {
    tasks_.push_back(table[i]);  // cannot fail: check_table bounded the count
    stats_[i] = TaskStats{};
    interval_us_[i] = std::llround(1e6 / table[i].rate_hz);
    next_due_us_[i] = 0;
  }
  return check;
}

int Scheduler::find_task(const char* name) const {
  if (name == nullptr) return -1;
  for (std::size_t i = 0; i < tasks_.size(); ++i)
    if (std::strcmp(tasks_[i].name, name) == 0) return static_cast<int>(i);
  return -1;
}

TickResult Scheduler::tick(std::int64_t tick_budget_us) { return tick(tick_budget_us, tick_budget_us); }

TickResult Scheduler::tick(std::int64_t tick_budget_us, std::int64_t skip_budget_us) {
  TickResult result;
  if (!initialised()) return result;

  // One reading of the schedule clock per tick: every task in this tick is
  // judged due or late against the same instant, whatever the others took.
  const std::int64_t now_us = schedule_clock_.now_us();
  const std::int64_t tick_start_us = duration_timer_.now_us();
  if (!started_) {
    for (std::size_t i = 0; i < tasks_.size(); ++i) next_due_us_[i] = now_us + tasks_[i].phase_us;
    started_ = true;
  }

  for (std::size_t i = 0; i < tasks_.size(); ++i) {
    if (now_us + due_tolerance_us_ < next_due_us_[i]) continue;
    const std::int64_t time_left_us = skip_budget_us - (duration_timer_.now_us() - tick_start_us);
    if (tasks_[i].budget_us > time_left_us) {
      // Stays due: it is considered again next tick, and counted again.
      ++stats_[i].skips;
      ++result.tasks_skipped;
      continue;
    }
    // Early by at most the tolerance counts as on time.
    const std::int64_t late_us = now_us > next_due_us_[i] ? now_us - next_due_us_[i] : 0;
    run_task(i, late_us);
    ++result.tasks_run;
    // Next grid point after now: on time gives due + interval; late by k
    // whole intervals drops those k runs rather than bunching them.
    const std::int64_t missed_intervals = late_us / interval_us_[i];
    next_due_us_[i] += (missed_intervals + 1) * interval_us_[i];
  }

  result.tick_time_us = duration_timer_.now_us() - tick_start_us;
  const std::int64_t spare_us = tick_budget_us > result.tick_time_us ? tick_budget_us - result.tick_time_us : 0;
  for (LoopStats* s : {&lifetime_, &window_}) {
    ++s->ticks;
    if (result.tick_time_us > tick_budget_us) ++s->tick_overruns;
    s->period_us += tick_budget_us > 0 ? tick_budget_us : 0;
    s->spare_us += spare_us;
    if (result.tick_time_us > s->max_tick_time_us) s->max_tick_time_us = result.tick_time_us;
  }
  return result;
}

void Scheduler::run_task(std::size_t i, std::int64_t late_us) {
  const Task& task = tasks_[i];
  TaskStats& s = stats_[i];
  if (late_us >= 2 * interval_us_[i]) ++s.slips;
  if (late_us > s.max_late_us) s.max_late_us = late_us;

  const std::int64_t start_us = duration_timer_.now_us();
  if (observer_ != nullptr) observer_->before_task(i, task.name);
  task.function(task.context);
  if (observer_ != nullptr) observer_->after_task(i, task.name);
  const std::int64_t took_us = duration_timer_.now_us() - start_us;

  if (s.runs == 0 || took_us < s.min_time_us) s.min_time_us = took_us;
  if (took_us > s.max_time_us) s.max_time_us = took_us;
  s.total_time_us += took_us;
  s.last_time_us = took_us;
  ++s.runs;
  if (took_us > task.budget_us) ++s.overruns;
}

}  // namespace loom::fw
