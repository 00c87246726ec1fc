#include "firmware/budget_report.hpp"

namespace loom::fw {

double task_load(const Scheduler& scheduler, std::size_t task_index) {
  const std::int64_t period_us = scheduler.loop_stats().period_us;
  if (period_us <= 0) return 0.0;
  return static_cast<double>(scheduler.task_stats(task_index).total_time_us) / static_cast<double>(period_us);
}

void write_budget_report(const Scheduler& scheduler, TextOut& out) {
  out.print("%-16s %8s %9s %8s %8s %8s %8s %8s %6s %6s %6s\n", "task", "rate_hz", "budget_us", "runs",
            "min_us", "mean_us", "max_us", "overruns", "slips", "skips", "load");
  for (std::size_t i = 0; i < scheduler.task_count(); ++i) {
    const Task& t = scheduler.task(i);
    const TaskStats& s = scheduler.task_stats(i);
    out.print("%-16s %8.2f %9lld %8u %8lld %8lld %8lld %8u %6u %6u %6.3f\n", t.name, t.rate_hz,
              static_cast<long long>(t.budget_us), s.runs, static_cast<long long>(s.min_time_us),
              static_cast<long long>(s.mean_time_us()), static_cast<long long>(s.max_time_us), s.overruns,
              s.slips, s.skips, task_load(scheduler, i));
  }
  const LoopStats& loop = scheduler.loop_stats();
  out.print("loop: ticks %llu, load %.3f, max tick %lld us, tick overruns %u\n",
            static_cast<unsigned long long>(loop.ticks), loop.load(),
            static_cast<long long>(loop.max_tick_time_us), loop.tick_overruns);
}

std::size_t format_budget_report(const Scheduler& scheduler, char* buffer, std::size_t capacity) {
  TextOut out(buffer, capacity);
  write_budget_report(scheduler, out);
  return out.length();
}

bool print_budget_report(const Scheduler& scheduler, std::FILE* file) {
  TextOut out(file);
  write_budget_report(scheduler, out);
  return !out.truncated();
}

}  // namespace loom::fw
