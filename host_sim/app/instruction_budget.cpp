// See instruction_budget.hpp.
#include "host_sim/app/instruction_budget.hpp"

#include <cmath>
#include <cstdio>

#include "host_sim/scoring/csv_fields.hpp"

namespace loom::host {

namespace {

double change_pct(double now, double before) { return before > 0 ? 100.0 * (now - before) / before : 0.0; }

// Worse than the baseline: more than the tolerance and more than the floor.
bool regressed(double now, double before, double tolerance_pct, double floor_instr) {
  return now - before > floor_instr && now > before * (1.0 + tolerance_pct / 100.0);
}

// A number in [min, max] (units for the message), else "PATH:LINE: column ...".
bool field_number(const std::string& text, const char* column, double min, double max, const char* units,
                  const std::string& where, double* out, std::string* error) {
  if (!parse_finite_number(text, out) || *out < min || *out > max) {
    char range[160];
    std::snprintf(range, sizeof range, "%s '%s' is not a number from %.17g to %.17g%s%s", column, text.c_str(), min,
                  max, units[0] != '\0' ? " " : "", units);
    *error = where + range;
    return false;
  }
  return true;
}

// Every board runs the same tasks (check_timetable: one row per TaskId), so
// the first profile's names are all of them.
bool known_task(const std::string& name) {
  const fw::BoardProfile& any = fw::kBoardProfiles[0];
  for (std::size_t i = 0; i < any.row_count; ++i)
    if (name == any.rows[i].name) return true;
  return false;
}

constexpr double kMaxSide_px = 1280;        // the frame-buffer capacity's width (README.md, recordings)
constexpr double kMaxCount_instr = 1e15;    // far above any task's run: a typo, not a measurement
constexpr double kMaxRuns = 1e7;

}  // namespace

const char* to_string(BudgetGate gate) { return gate == BudgetGate::kBaseline ? "baseline" : "budget"; }

bool parse_budget_gate(const std::string& text, BudgetGate* gate) {
  if (text == "budget") *gate = BudgetGate::kBudget;
  else if (text == "baseline") *gate = BudgetGate::kBaseline;
  else return false;
  return true;
}

BudgetVerdict judge_task(const TaskInstructions& measured, const InstructionBudget& budget,
                         const TaskInstructions* baseline, double tolerance_pct, double noise_floor_instr) {
  BudgetVerdict v;
  v.ran = measured.runs > 0;
  v.over_budget = measured.max_instr > budget.budget_instr;
  v.margin_pct = budget.budget_instr > 0 ? 100.0 * (budget.budget_instr - measured.max_instr) / budget.budget_instr : 0;
  if (baseline != nullptr) {
    v.has_baseline = true;
    v.runs_differ = baseline->runs != measured.runs;
    v.baseline_over_budget = baseline->max_instr > budget.budget_instr;
    v.mean_change_pct = change_pct(measured.mean_instr, baseline->mean_instr);
    v.max_change_pct = change_pct(measured.max_instr, baseline->max_instr);
    v.above_baseline = regressed(measured.mean_instr, baseline->mean_instr, tolerance_pct, noise_floor_instr) ||
                       regressed(measured.max_instr, baseline->max_instr, tolerance_pct, noise_floor_instr);
  }
  return v;
}

std::vector<InstructionBudget> budgets_of_profile(const fw::BoardProfile& board) {
  std::vector<InstructionBudget> out;
  if (!(board.instructions_per_s > 0)) return out;
  for (std::size_t i = 0; i < board.row_count; ++i) {
    InstructionBudget b;
    b.profile = board.name;
    b.task = board.rows[i].name;
    b.time_budget_us = static_cast<double>(board.rows[i].budget_us);
    b.target_instr_per_s = board.instructions_per_s;
    b.budget_instr = b.time_budget_us * 1e-6 * b.target_instr_per_s;
    out.push_back(b);
  }
  return out;
}

double frame_allowance_instr(const fw::BoardProfile& board) {
  const fw::TimetableCheck c = fw::check_timetable(board.rows, board.row_count, board.camera_rate_hz);
  return static_cast<double>(c.frame_allowance_us - fw::kSchedulerOverhead_us) * 1e-6 * board.instructions_per_s;
}

bool read_instruction_baseline(const std::string& path, std::vector<BaselineRow>* rows, std::string* error) {
  std::vector<CsvRow> lines;
  if (!read_csv_columns(path,
                        {"profile", "width_px", "height_px", "task", "frames_per_set", "runs", "mean_instr", "max_instr"},
                        true, &lines, error))
    return false;
  for (const auto& [line_no, f] : lines) {
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    BaselineRow b;
    double w = 0, h = 0, frames = 0, runs = 0;
    if (!field_number(f[1], "width_px", 16, kMaxSide_px, "px", where, &w, error) ||
        !field_number(f[2], "height_px", 16, kMaxSide_px, "px", where, &h, error) ||
        !field_number(f[4], "frames_per_set", 1, 100000, "frames", where, &frames, error) ||
        !field_number(f[5], "runs", 0, kMaxRuns, "runs", where, &runs, error) ||
        !field_number(f[6], "mean_instr", 0, kMaxCount_instr, "instructions", where, &b.counts.mean_instr, error) ||
        !field_number(f[7], "max_instr", 0, kMaxCount_instr, "instructions", where, &b.counts.max_instr, error))
      return false;
    b.counts.profile = f[0];
    if (fw::find_board_profile(b.counts.profile.c_str()) == nullptr) {
      *error = where + "profile '" + b.counts.profile + "' is not one of " + fw::kBoardProfileChoices;
      return false;
    }
    b.counts.width_px = static_cast<int>(w);
    b.counts.height_px = static_cast<int>(h);
    b.counts.task = f[3];
    b.counts.runs = static_cast<int>(runs);
    b.frames_per_set = static_cast<int>(frames);
    if (!known_task(b.counts.task)) {
      *error = where + "task '" + b.counts.task + "' is not in firmware/task_table.hpp";
      return false;
    }
    rows->push_back(b);
  }
  return true;
}

std::string format_instruction_baseline(const std::vector<TaskInstructions>& counts, int frames_per_set) {
  std::string text =
      "# Instructions per task run measured by `loom_sim budget-check` under callgrind (x86-64 host build),\n"
      "# the reference for its 5 % gate. Rewrite with `loom_sim budget-check --update-baseline` after an\n"
      "# intended change (docs/timing-budget.md, \"Instruction budgets\").\n"
      "profile,width_px,height_px,task,frames_per_set,runs,mean_instr,max_instr\n";
  for (const TaskInstructions& c : counts) {
    char row[256];
    std::snprintf(row, sizeof row, "%s,%d,%d,%s,%d,%d,%.0f,%.0f\n", c.profile.c_str(), c.width_px, c.height_px,
                  c.task.c_str(),
                  frames_per_set, c.runs, std::round(c.mean_instr), c.max_instr);
    text += row;
  }
  return text;
}

const InstructionBudget* find_budget(const std::vector<InstructionBudget>& rows, const std::string& profile,
                                     const std::string& task) {
  for (const InstructionBudget& b : rows)
    if (b.profile == profile && b.task == task) return &b;
  return nullptr;
}

const BaselineRow* find_baseline(const std::vector<BaselineRow>& rows, const std::string& profile,
                                 const std::string& task) {
  for (const BaselineRow& b : rows)
    if (b.counts.profile == profile && b.counts.task == task) return &b;
  return nullptr;
}

}  // namespace loom::host
