// `loom_sim budget-check`: the instructions of each firmware task per run,
// counted under valgrind's callgrind on a fixed rendered workload
// (host_sim/app/budget_workload.hpp) at 320x240 and 640x480, against the
// committed instruction budgets and baseline (host_sim/budgets/); exit 1
// when a task is over its budget or more than 5 % above its baseline
// (docs/timing-budget.md, "Instruction budgets").
//   loom_sim budget-check [--frames N] [--budgets FILE] [--baseline FILE]
//                         [--update-baseline] [--valgrind PATH] [--jobs J]
// It starts itself under valgrind for each size (`--workload`, internal).
#pragma once
#include "host_sim/app/cli_args.hpp"

namespace loom::host {

// Frames per rendered set (approach, intruders) at each size; the
// committed baseline is measured with this many.
inline constexpr int kDefaultBudgetFramesPerSet = 12;

// budgets_dir: the folder of instruction_budgets.csv and instruction_baseline.csv.
int run_budget_check_command(const CliArgs& args, const char* budgets_dir);

}  // namespace loom::host
