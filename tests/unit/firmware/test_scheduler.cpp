// The cooperative scheduler on a stepped clock: rates, budgets, skips,
// slips, overruns, load and table checks (docs/scheduler.md).
#include <doctest/doctest.h>

#include <cstdio>
#include <cstring>
#include <iterator>

#include "firmware/budget_report.hpp"
#include "firmware/scheduler.hpp"
#include "hal/clock.hpp"

namespace {

using loom::fw::Scheduler;
using loom::fw::TableError;
using loom::fw::Task;
using loom::hal::SteppedClock;

// A task body that counts its calls and "takes" work_us of the shared clock.
struct Work {
  SteppedClock* clock = nullptr;
  std::int64_t work_us = 0;
  int calls = 0;
};

void do_work(void* context) {
  auto* w = static_cast<Work*>(context);
  ++w->calls;
  w->clock->advance_us(w->work_us);
}

void do_nothing(void*) {}

// Ticks at loop_period_us for duration_us, the loop stepping the clock to
// each tick boundary (as the simulation loop does).
void run_loop(Scheduler& scheduler, SteppedClock& clock, std::int64_t loop_period_us, std::int64_t duration_us) {
  const std::int64_t start_us = clock.now_us();
  for (std::int64_t t_us = 0; t_us < duration_us; t_us += loop_period_us) {
    clock.set_us(start_us + t_us);
    scheduler.tick(loop_period_us);
  }
}

// A 100 Hz and a 10 Hz task on one stepped clock, each taking a fixed time
// per run, with budgets that fit.
struct TwoRates {
  static constexpr double kFast_hz = 100.0;
  static constexpr double kSlow_hz = 10.0;
  SteppedClock clock;
  Work fast;
  Work slow;
  Scheduler scheduler{clock, clock};

  TwoRates(std::int64_t fast_work_us, std::int64_t slow_work_us)
      : fast{&clock, fast_work_us, 0}, slow{&clock, slow_work_us, 0} {
    const Task table[] = {
        // function  context  name    rate_hz   budget_us               priority
        {&do_work,   &fast,   "fast", kFast_hz, fast_work_us + 500,     0},
        {&do_work,   &slow,   "slow", kSlow_hz, slow_work_us + 1000,    1},
    };
    REQUIRE(scheduler.init(table).ok());
  }
};

// One task whose runs take work_us of `timer`; due-ness follows `schedule`.
struct OneTask {
  Work work;
  Scheduler scheduler;

  OneTask(SteppedClock& schedule, SteppedClock& timer, double rate_hz, std::int64_t work_us, std::int64_t budget_us)
      : work{&timer, work_us, 0}, scheduler{schedule, timer} {
    const Task table[] = {
        // function  context  name    rate_hz  budget_us  priority
        {&do_work,   &work,   "task", rate_hz, budget_us, 0},
    };
    REQUIRE(scheduler.init(table).ok());
  }
};

}  // namespace

TEST_CASE("a 100 Hz and a 10 Hz task run 100 and 10 times in one second of ticks") {
  TwoRates loop(0, 0);
  const std::int64_t duration_us = 1'000'000;
  std::int64_t loop_period_us = 0;
  SUBCASE("with a loop period that divides both intervals") { loop_period_us = 2500; }
  SUBCASE("with a loop period that divides neither (no drift)") { loop_period_us = 3000; }
  run_loop(loop.scheduler, loop.clock, loop_period_us, duration_us);

  const double duration_s = static_cast<double>(duration_us) * 1e-6;
  CHECK(loop.fast.calls == static_cast<int>(TwoRates::kFast_hz * duration_s));
  CHECK(loop.slow.calls == static_cast<int>(TwoRates::kSlow_hz * duration_s));
  const auto& fast = loop.scheduler.task_stats(0);
  CHECK(fast.runs == static_cast<std::uint32_t>(loop.fast.calls));
  CHECK(loop.scheduler.task_stats(1).runs == static_cast<std::uint32_t>(loop.slow.calls));
  CHECK(fast.skips == 0);
  CHECK(fast.slips == 0);
  CHECK(fast.overruns == 0);
}

TEST_CASE("a task that takes longer than its budget counts an overrun per run and keeps running") {
  SteppedClock clock;
  const std::int64_t budget_us = 1000;
  Work late{&clock, budget_us + 500, 0};
  Work fine{&clock, budget_us, 0};  // exactly the budget is not an overrun
  const Task table[] = {
      // function  context  name       rate_hz  budget_us  priority
      {&do_work,   &late,   "overrun", 100.0,   budget_us, 0},
      {&do_work,   &fine,   "exact",   100.0,   budget_us, 0},
  };
  Scheduler scheduler(clock, clock);
  REQUIRE(scheduler.init(table).ok());
  run_loop(scheduler, clock, 10'000, 100'000);

  const auto& over = scheduler.task_stats(0);
  CHECK(over.runs == 10);
  CHECK(over.overruns == over.runs);
  CHECK(over.max_time_us == late.work_us);
  CHECK(over.min_time_us == late.work_us);
  CHECK(over.mean_time_us() == late.work_us);
  CHECK(scheduler.task_stats(1).overruns == 0);
  CHECK(scheduler.task_stats(1).runs == 10);
  // The app finds the task by name to decide its reaction.
  CHECK(scheduler.find_task("overrun") == 0);
  CHECK(scheduler.find_task("absent") == -1);
}

TEST_CASE("a task starved by a higher-priority hog is skipped, then runs late and slips") {
  SteppedClock clock;
  const std::int64_t loop_period_us = 10'000;
  Work hog{&clock, 9000, 0};
  Work victim{&clock, 100, 0};
  const Task table[] = {
      // function  context  name      rate_hz  budget_us  priority
      {&do_work,   &hog,    "hog",    100.0,   9000,      0},
      {&do_work,   &victim, "victim", 10.0,    2000,      5},
  };
  Scheduler scheduler(clock, clock);
  REQUIRE(scheduler.init(table).ok());

  // GIVEN the hog leaves 1000 us per tick, WHEN the victim needs 2000 us,
  // THEN it is skipped every tick it is due and never runs.
  const int starved_ticks = 50;
  run_loop(scheduler, clock, loop_period_us, starved_ticks * loop_period_us);
  CHECK(victim.calls == 0);
  CHECK(scheduler.task_stats(1).skips == static_cast<std::uint32_t>(starved_ticks));
  CHECK(scheduler.task_stats(1).slips == 0);

  // WHEN the hog goes quiet, THEN the victim runs at once, 0.5 s after it was
  // first due: far more than two of its intervals late, one slip.
  hog.work_us = 0;
  clock.set_us(starved_ticks * loop_period_us);
  scheduler.tick(loop_period_us);
  CHECK(victim.calls == 1);
  const auto& s = scheduler.task_stats(1);
  CHECK(s.slips == 1);
  CHECK(s.max_late_us == starved_ticks * loop_period_us);
  CHECK(s.max_late_us >= 2 * scheduler.task_interval_us(1));

  // AND it resumes on its own grid (no burst of catch-up runs): one run per interval.
  const int calls_before = victim.calls;
  clock.set_us((starved_ticks + 1) * loop_period_us);
  run_loop(scheduler, clock, loop_period_us, 1'000'000);
  CHECK(victim.calls - calls_before == 10);
  CHECK(scheduler.task_stats(1).slips == 1);
}

TEST_CASE("a task late by less than two intervals is not a slip") {
  SteppedClock clock;
  OneTask one(clock, clock, 100.0, 0, 100);
  Scheduler& scheduler = one.scheduler;
  const std::int64_t interval_us = scheduler.task_interval_us(0);
  scheduler.tick(1000);               // t = 0: runs, next due at one interval
  clock.set_us(3 * interval_us - 1);  // due at 1 interval: late by 2 intervals - 1 us
  scheduler.tick(1000);
  CHECK(scheduler.task_stats(0).slips == 0);
  clock.set_us(5 * interval_us);      // due at 3 intervals: late by exactly 2
  scheduler.tick(1000);
  CHECK(scheduler.task_stats(0).slips == 1);
  CHECK(one.work.calls == 3);
}

TEST_CASE("load is 1 - spare / period over the window, for known task times") {
  TwoRates loop(2000, 5000);
  Scheduler& scheduler = loop.scheduler;
  const std::int64_t loop_period_us = 10'000;
  const std::int64_t duration_us = 1'000'000;
  run_loop(scheduler, loop.clock, loop_period_us, duration_us);

  const double duration_s = static_cast<double>(duration_us) * 1e-6;
  const double busy_us = TwoRates::kFast_hz * duration_s * static_cast<double>(loop.fast.work_us) +
                         TwoRates::kSlow_hz * duration_s * static_cast<double>(loop.slow.work_us);
  const double expected_load = busy_us / static_cast<double>(duration_us);
  const auto& lifetime = scheduler.loop_stats();
  CHECK(lifetime.ticks == static_cast<std::uint64_t>(duration_us / loop_period_us));
  CHECK(lifetime.period_us == duration_us);
  CHECK(lifetime.load() == doctest::Approx(expected_load));
  CHECK(lifetime.max_tick_time_us == loop.fast.work_us + loop.slow.work_us);
  CHECK(lifetime.tick_overruns == 0);
  // Each task's share of the loop time adds up to the load (the stepped clock has no overhead).
  double share_sum = 0.0;
  for (std::size_t i = 0; i < scheduler.task_count(); ++i) share_sum += loom::fw::task_load(scheduler, i);
  CHECK(share_sum == doctest::Approx(expected_load));
  const std::uint64_t lifetime_ticks = lifetime.ticks;

  // A new window of two ticks: both tasks due in the first, only the fast one in the second.
  scheduler.reset_window();
  loop.clock.set_us(duration_us);
  scheduler.tick(loop_period_us);
  loop.clock.set_us(duration_us + loop_period_us);
  scheduler.tick(loop_period_us);
  const double window_expected = static_cast<double>(2 * loop.fast.work_us + loop.slow.work_us) /
                                 static_cast<double>(2 * loop_period_us);
  CHECK(scheduler.window_stats().ticks == 2);
  CHECK(scheduler.window_stats().load() == doctest::Approx(window_expected));
  CHECK(scheduler.loop_stats().ticks == lifetime_ticks + 2);  // the lifetime figures go on
}

TEST_CASE("a tick whose tasks run past the period counts a tick overrun and load saturates at 1") {
  SteppedClock clock;
  OneTask heavy(clock, clock, 100.0, 12'000, 5000);
  Scheduler& scheduler = heavy.scheduler;
  const auto result = scheduler.tick(10'000);
  CHECK(result.tasks_run == 1);
  CHECK(result.tick_time_us == heavy.work.work_us);
  CHECK(scheduler.loop_stats().tick_overruns == 1);
  CHECK(scheduler.loop_stats().load() == doctest::Approx(1.0));
  CHECK(scheduler.task_stats(0).overruns == 1);
}

TEST_CASE("schedule clock and duration timer are separate: due-ness follows one, run time the other") {
  SteppedClock schedule;
  SteppedClock timer;
  OneTask one(schedule, timer, 10.0, 300, 1000);
  Scheduler& scheduler = one.scheduler;
  const Work& w = one.work;
  for (int i = 0; i < 10; ++i) scheduler.tick(1000);  // schedule clock still at 0
  CHECK(w.calls == 1);
  CHECK(scheduler.task_stats(0).max_time_us == w.work_us);
  schedule.set_us(scheduler.task_interval_us(0));
  scheduler.tick(1000);
  CHECK(w.calls == 2);
}

TEST_CASE("init rejects bad tables and says which row") {
  SteppedClock clock;
  Scheduler scheduler(clock, clock);
  const Task good = {&do_nothing, nullptr, "ok", 10.0, 100, 1};

  SUBCASE("empty") {
    CHECK(scheduler.init(loom::Span<const Task>()).error == TableError::kEmpty);
  }
  SUBCASE("too many rows") {
    Task rows[loom::cap::kMaxTasks + 1];
    for (auto& r : rows) r = good;
    const auto check = scheduler.init(rows);
    CHECK(check.error == TableError::kTooManyTasks);
  }
  SUBCASE("one bad field per case") {
    Task bad = good;
    TableError expected = TableError::kOk;
    SUBCASE("null function") { bad.function = nullptr; expected = TableError::kNullFunction; }
    SUBCASE("null name") { bad.name = nullptr; expected = TableError::kNullName; }
    SUBCASE("zero rate") { bad.rate_hz = 0.0; expected = TableError::kBadRate; }
    SUBCASE("negative rate") { bad.rate_hz = -5.0; expected = TableError::kBadRate; }
    SUBCASE("rate above 1 MHz") { bad.rate_hz = 2e6; expected = TableError::kBadRate; }
    SUBCASE("zero budget") { bad.budget_us = 0; expected = TableError::kBadBudget; }
    SUBCASE("unsorted priority") { bad.priority = 0; expected = TableError::kNotSortedByPriority; }
    const Task rows[] = {good, bad};
    const auto check = scheduler.init(rows);
    CHECK(check.error == expected);
    CHECK(check.task_index == 1);
    CHECK(std::strlen(loom::fw::to_string(check.error)) > 0);
  }
  // A refused table leaves nothing to run.
  CHECK_FALSE(scheduler.initialised());
  CHECK(scheduler.tick(1000).tasks_run == 0);
  CHECK(scheduler.loop_stats().ticks == 0);
}

TEST_CASE("scheduler: a rate too slow for the int64 us grid is refused at init, not rounded into an overflow") {
  // 1e-300 Hz (a mistyped frame rate) gave interval_us = llround(1e306):
  // undefined; the table check now refuses it with a defined error.
  SteppedClock clock;
  Scheduler scheduler(clock, clock);
  const Task good = {&do_nothing, nullptr, "ok", 10.0, 100, 1};
  for (const double rate_hz : {1e-300, 1e-12, 9.99e-4}) {
    CAPTURE(rate_hz);
    Task slow = good;
    slow.rate_hz = rate_hz;
    const Task rows[] = {good, slow};
    const auto check = scheduler.init(rows);
    CHECK_FALSE(check.ok());
    CHECK(check.task_index == 1);
    CHECK(std::strstr(loom::fw::to_string(check.error), "1e-3") != nullptr);
    CHECK_FALSE(scheduler.initialised());
  }
  // The slowest accepted rate runs once per 1000 s on its grid.
  Task slowest = good;
  slowest.rate_hz = 1e-3;
  const Task rows[] = {good, slowest};
  REQUIRE(scheduler.init(rows).ok());
  CHECK(scheduler.task_interval_us(1) == 1000000000LL);
  scheduler.tick(1000);
  clock.set_us(999999999);
  scheduler.tick(1000);
  clock.set_us(1000000000);
  scheduler.tick(1000);
  CHECK(scheduler.task_stats(1).runs == 2);
}

TEST_CASE("a table can be checked at compile time") {
  static constexpr Task kTable[] = {
      // function     context  name  rate_hz  budget_us  priority
      {&do_nothing,   nullptr, "a",  50.0,    100,       0},
      {&do_nothing,   nullptr, "b",  50.0,    100,       0},
      {&do_nothing,   nullptr, "c",  1.0,     100,       2},
  };
  static_assert(loom::fw::check_table(kTable, std::size(kTable)).ok(), "table is valid");
  static constexpr Task kUnsorted[] = {
      {&do_nothing, nullptr, "a", 50.0, 100, 3},
      {&do_nothing, nullptr, "b", 50.0, 100, 2},
  };
  static_assert(loom::fw::check_table(kUnsorted, std::size(kUnsorted)).error == TableError::kNotSortedByPriority,
                "unsorted is refused");
  CHECK(loom::fw::check_table(kTable, std::size(kTable)).ok());
}

TEST_CASE("the budget report has one row per task with its counters, and is cut cleanly when the buffer is small") {
  SteppedClock clock;
  Work w{&clock, 1500, 0};
  const Task table[] = {
      // function  context  name        rate_hz  budget_us  priority
      {&do_work,   &w,      "detector", 10.0,    1000,      0},
      {&do_nothing, nullptr, "idle",    1.0,     10,        1},
  };
  Scheduler scheduler(clock, clock);
  REQUIRE(scheduler.init(table).ok());
  run_loop(scheduler, clock, 10'000, 1'000'000);

  char report[2048];
  const std::size_t length = loom::fw::format_budget_report(scheduler, report, sizeof(report));
  REQUIRE(length < sizeof(report));
  CHECK(std::strlen(report) == length);
  CHECK(std::strstr(report, "overruns") != nullptr);
  CHECK(std::strstr(report, "detector") != nullptr);
  CHECK(std::strstr(report, "idle") != nullptr);
  CHECK(std::strstr(report, "loop: ticks 100") != nullptr);
  // The detector row carries its run count and overruns (each run was over budget).
  char expected_counts[64];
  std::snprintf(expected_counts, sizeof(expected_counts), "%8u %8lld %8lld %8lld %8u",
                scheduler.task_stats(0).runs, static_cast<long long>(w.work_us),
                static_cast<long long>(w.work_us), static_cast<long long>(w.work_us),
                scheduler.task_stats(0).overruns);
  CHECK(std::strstr(report, expected_counts) != nullptr);
  CHECK(scheduler.task_stats(0).overruns == 10);

  char small[40];
  const std::size_t cut_length = loom::fw::format_budget_report(scheduler, small, sizeof(small));
  CHECK(cut_length == length);  // says how much room the whole report needs
  CHECK(std::strlen(small) == sizeof(small) - 1);
  CHECK(std::strncmp(small, report, sizeof(small) - 1) == 0);

  std::FILE* file = std::tmpfile();
  REQUIRE(file != nullptr);
  CHECK(loom::fw::print_budget_report(scheduler, file));
  CHECK(static_cast<std::size_t>(std::ftell(file)) == length);
  std::fclose(file);
}
