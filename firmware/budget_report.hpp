// The end-of-replay timing table: one row per task (name, rate_hz,
// budget_us, runs, min/mean/max us, overruns, slips, skips, load) and a loop
// line (ticks, load, longest tick). Written into a caller buffer (snprintf
// rules: always terminated, cut when too small) or to a FILE*; no heap.
#pragma once
#include <cstddef>
#include <cstdio>

#include "firmware/scheduler.hpp"
#include "firmware/text_out.hpp"

namespace loom::fw {

// A task's share of all loop time since init(): its total run time over the
// summed tick budgets. The column sums (with loop overhead) to the loop load.
double task_load(const Scheduler& scheduler, std::size_t task_index);

void write_budget_report(const Scheduler& scheduler, TextOut& out);

// Returns the length of the whole report; >= capacity means it was cut.
std::size_t format_budget_report(const Scheduler& scheduler, char* buffer, std::size_t capacity);
// False when the FILE* refused a write.
bool print_budget_report(const Scheduler& scheduler, std::FILE* file);

}  // namespace loom::fw
