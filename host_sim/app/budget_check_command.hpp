// `loom_sim budget-check`: the instructions of each firmware task per run,
// counted under valgrind's callgrind on a fixed rendered workload
// (host_sim/app/budget_workload.hpp) for each board profile at its camera
// size and rate, running its timetable, against the board's instruction
// budgets (its timetable's budget_us x its instructions per second,
// firmware/board_profiles.hpp) and the committed baseline
// (host_sim/budgets/); exit 1 when a task is over its budget, the fullest
// frame over the board's frame, or a task more than 5 % above its baseline
// (docs/timing-budget.md, "Instruction budgets").
//   loom_sim budget-check [--profile pi4,pi5] [--frames N] [--baseline FILE]
//                         [--update-baseline] [--valgrind PATH] [--jobs J]
// It starts itself under valgrind for each board (`--workload`, internal).
#pragma once
#include "host_sim/app/cli_args.hpp"

namespace loom::host {

// Frames per rendered set (approach, intruders) for each board; the
// committed baseline is measured with this many.
inline constexpr int kDefaultBudgetFramesPerSet = 12;

// budgets_dir: the folder of instruction_baseline.csv.
int run_budget_check_command(const CliArgs& args, const char* budgets_dir);

}  // namespace loom::host
