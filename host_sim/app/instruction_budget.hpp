// `loom_sim budget-check`'s figures and its verdict: per board profile and
// task, the instructions of one run (mean and max over the runs, counted
// under callgrind), the instruction budget (the task's time budget in the
// board's timetable, firmware/board_profiles.hpp, x the board's instructions
// per second) and the committed baseline (docs/timing-budget.md,
// "Instruction budgets").
// Host tool: std::string and std::vector.
#pragma once
#include <string>
#include <vector>

#include "firmware/board_profiles.hpp"

namespace loom::host {

// A run more than this above the baseline's (mean or max) fails the gate.
inline constexpr double kBaselineTolerance_pct = 5.0;
// Changes smaller than this many instructions are never a regression:
// 20,000 instructions are 13 us at the Pi 4 figure (1.5e9 instructions/s),
// under 0.3 % of the smallest time budget (decide, 500 us) and 4 % of
// decide's own count, while a few hundred instructions of libc's bookkeeping
// (a PGM header, a buffered write) may differ with the file system state.
inline constexpr double kBaselineNoiseFloor_instr = 20000.0;

// One task's counted runs under one board profile (at its camera size).
struct TaskInstructions {
  std::string profile;  // BoardProfile::name
  int width_px = 0;
  int height_px = 0;
  std::string task;
  int runs = 0;
  double mean_instr = 0;  // instructions per run, mean over the runs
  double max_instr = 0;   // the longest run
};

// One task's instruction budget on one board.
struct InstructionBudget {
  std::string profile;
  std::string task;
  double time_budget_us = 0;      // the board's timetable, budget_us
  double target_instr_per_s = 0;  // BoardProfile::instructions_per_s
  double budget_instr = 0;        // time_budget_us x 1e-6 x target_instr_per_s
};

// Every row of the board's timetable as an instruction budget; empty for a
// profile that is not an instruction target (instructions_per_s 0).
std::vector<InstructionBudget> budgets_of_profile(const fw::BoardProfile& board);
// The most instructions one frame may take on the board: its allowance
// (the camera period less the margin and the scheduler's overhead,
// firmware/task_table.hpp) x its instructions per second.
double frame_allowance_instr(const fw::BoardProfile& board);

// One row of host_sim/budgets/instruction_baseline.csv: a TaskInstructions
// measured on the reference build, with the frames per set it was measured on.
struct BaselineRow {
  TaskInstructions counts;
  int frames_per_set = 0;
};

// What fails budget-check (its --gate):
//  kBudget    every task's longest run within its budget and the fullest
//             frame within the board's, and nothing worse than the baseline;
//  kBaseline  nothing worse than the baseline: a task or frame over budget
//             fails only when the baseline's was within it (a new miss),
//             besides the 5 % rule; the misses the baseline already has are
//             printed as such. CI's gate while detect and motion are over
//             the boards' budgets: a change that adds work fails, the known
//             misses do not hide every other result (docs/timing-budget.md,
//             "The gate").
enum class BudgetGate { kBudget, kBaseline };
const char* to_string(BudgetGate gate);
// "budget" or "baseline"; false for anything else.
bool parse_budget_gate(const std::string& text, BudgetGate* gate);

// What the gate says about one task at one size.
struct BudgetVerdict {
  bool ran = false;             // the task ran at least once
  bool over_budget = false;     // the longest run is above the budget
  bool has_baseline = false;
  bool baseline_over_budget = false;  // the baseline's longest run was above the budget too
  bool above_baseline = false;  // mean or max more than the tolerance (and the floor) above the baseline
  bool runs_differ = false;     // another run count than the baseline's: another workload
  double margin_pct = 0;        // (budget - max) / budget x 100; negative when over
  double mean_change_pct = 0;   // (mean - baseline mean) / baseline mean x 100
  double max_change_pct = 0;
  bool known_miss() const { return over_budget && baseline_over_budget; }
  bool ok(BudgetGate gate = BudgetGate::kBudget) const {
    const bool budget_ok = !over_budget || (gate == BudgetGate::kBaseline && known_miss());
    return ran && budget_ok && !above_baseline && !runs_differ;
  }
};

// The verdict for `measured` against its budget and (nullable) baseline.
// A task without a baseline row is judged against its budget only.
BudgetVerdict judge_task(const TaskInstructions& measured, const InstructionBudget& budget,
                         const TaskInstructions* baseline, double tolerance_pct = kBaselineTolerance_pct,
                         double noise_floor_instr = kBaselineNoiseFloor_instr);

// Reader: false with the file, the line and what is wrong (a missing
// column, a value outside its range in the column's units, an unknown
// profile or task).
bool read_instruction_baseline(const std::string& path, std::vector<BaselineRow>* rows, std::string* error);
// The baseline file's text for these counts (header and comment included).
std::string format_instruction_baseline(const std::vector<TaskInstructions>& counts, int frames_per_set);

// The row for (profile, task), null when there is none.
const InstructionBudget* find_budget(const std::vector<InstructionBudget>& rows, const std::string& profile,
                                     const std::string& task);
const BaselineRow* find_baseline(const std::vector<BaselineRow>& rows, const std::string& profile,
                                 const std::string& task);

}  // namespace loom::host
