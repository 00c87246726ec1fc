// budget-check's verdict (host_sim/app/instruction_budget.hpp): a task's
// longest run against its instruction budget, its mean and max against the
// baseline with the 5 % tolerance and the noise floor; the CSV readers'
// refusals; the callgrind dump's summary line.
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "firmware/task_table.hpp"
#include "host_sim/app/callgrind_task_counter.hpp"
#include "host_sim/app/instruction_budget.hpp"

using loom::host::BudgetVerdict;
using loom::host::InstructionBudget;
using loom::host::TaskInstructions;

namespace {

TaskInstructions counts(double mean, double max, int runs = 48) {
  TaskInstructions t;
  t.profile = "pi4";
  t.width_px = 320;
  t.height_px = 240;
  t.task = "detect";
  t.runs = runs;
  t.mean_instr = mean;
  t.max_instr = max;
  return t;
}

InstructionBudget budget(double instr) {
  InstructionBudget b;
  b.profile = "pi4";
  b.task = "detect";
  b.time_budget_us = 30000;
  b.target_instr_per_s = instr / 0.03;
  b.budget_instr = instr;
  return b;
}

std::string write_temp(const std::string& text) {
  char path[] = "/tmp/loom-budget-test-XXXXXX";
  const int fd = ::mkstemp(path);
  REQUIRE(fd >= 0);
  std::FILE* f = ::fdopen(fd, "wb");
  REQUIRE(f != nullptr);
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}

}  // namespace

TEST_CASE("budget-check verdict: over the budget fails, at the budget passes, margin in percent of the budget") {
  const InstructionBudget b = budget(40e6);
  BudgetVerdict v = loom::host::judge_task(counts(30e6, 40e6), b, nullptr);
  CHECK(v.ok());
  CHECK_FALSE(v.has_baseline);
  CHECK(v.margin_pct == doctest::Approx(0.0));
  v = loom::host::judge_task(counts(30e6, 40e6 + 1), b, nullptr);
  CHECK(v.over_budget);
  CHECK_FALSE(v.ok());
  CHECK(v.margin_pct < 0.0);
  v = loom::host::judge_task(counts(20e6, 30e6), b, nullptr);
  CHECK(v.margin_pct == doctest::Approx(25.0));
}

TEST_CASE("budget-check verdict: more than 5 % above the baseline (mean or max) fails; 5 % or less passes") {
  const InstructionBudget b = budget(1e9);
  const TaskInstructions base = counts(10e6, 20e6);
  BudgetVerdict v = loom::host::judge_task(counts(10.5e6, 21e6), b, &base);  // exactly +5 %
  CHECK(v.ok());
  CHECK(v.max_change_pct == doctest::Approx(5.0));
  CHECK(v.mean_change_pct == doctest::Approx(5.0));
  v = loom::host::judge_task(counts(10e6, 21.2e6), b, &base);  // max +6 %
  CHECK(v.above_baseline);
  CHECK_FALSE(v.ok());
  v = loom::host::judge_task(counts(10.6e6, 20e6), b, &base);  // mean +6 %
  CHECK(v.above_baseline);
  v = loom::host::judge_task(counts(5e6, 10e6), b, &base);  // faster is never a failure
  CHECK(v.ok());
  CHECK(v.max_change_pct == doctest::Approx(-50.0));
}

TEST_CASE("budget-check verdict: changes under the noise floor pass, other run counts and no runs fail") {
  const InstructionBudget b = budget(1e6);
  const TaskInstructions tiny = counts(2000, 3000);
  // +50 % but only 1500 instructions: below kBaselineNoiseFloor_instr.
  CHECK(loom::host::judge_task(counts(3000, 4500), b, &tiny).ok());
  const double over_floor = 3000 + loom::host::kBaselineNoiseFloor_instr + 1;
  CHECK(loom::host::judge_task(counts(2000, over_floor), b, &tiny).above_baseline);
  const TaskInstructions base = counts(2000, 3000, 48);
  CHECK(loom::host::judge_task(counts(2000, 3000, 47), b, &base).runs_differ);
  CHECK_FALSE(loom::host::judge_task(counts(0, 0, 0), b, nullptr).ok());
}

TEST_CASE("budget-check --gate baseline: a miss the baseline has is reported, a new miss or a regression fails") {
  using loom::host::BudgetGate;
  const InstructionBudget b = budget(30e6);
  const TaskInstructions over_base = counts(45e6, 52e6);
  // Over budget as the baseline, within 5 %: fails the budget gate only.
  BudgetVerdict v = loom::host::judge_task(counts(45e6, 52e6), b, &over_base);
  CHECK(v.over_budget);
  CHECK(v.baseline_over_budget);
  CHECK(v.known_miss());
  CHECK_FALSE(v.ok(BudgetGate::kBudget));
  CHECK(v.ok(BudgetGate::kBaseline));
  // The same miss 10 % worse: fails both.
  v = loom::host::judge_task(counts(49.5e6, 57.2e6), b, &over_base);
  CHECK(v.above_baseline);
  CHECK_FALSE(v.ok(BudgetGate::kBaseline));
  // A task the baseline had within budget, now over it by less than 5 %: a new miss.
  const TaskInstructions within_base = counts(28e6, 29.5e6);
  v = loom::host::judge_task(counts(28e6, 30.5e6), b, &within_base);
  CHECK_FALSE(v.above_baseline);
  CHECK_FALSE(v.known_miss());
  CHECK_FALSE(v.ok(BudgetGate::kBaseline));
  // Without a baseline an over-budget task is never a known miss.
  CHECK_FALSE(loom::host::judge_task(counts(45e6, 52e6), b, nullptr).ok(BudgetGate::kBaseline));
  // Names.
  BudgetGate gate = BudgetGate::kBudget;
  CHECK(loom::host::parse_budget_gate("baseline", &gate));
  CHECK(gate == BudgetGate::kBaseline);
  CHECK(std::string(loom::host::to_string(gate)) == "baseline");
  CHECK(loom::host::parse_budget_gate("budget", &gate));
  CHECK(gate == BudgetGate::kBudget);
  CHECK_FALSE(loom::host::parse_budget_gate("report-only", &gate));
}

TEST_CASE("budget-check budgets: each row of a board's timetable at its instructions per second; the frame's allowance") {
  const loom::fw::BoardProfile& pi4 = loom::fw::board_profile(loom::fw::BoardId::kPi4);
  const std::vector<InstructionBudget> rows = loom::host::budgets_of_profile(pi4);
  REQUIRE(rows.size() == pi4.row_count);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    CHECK(rows[i].profile == "pi4");
    CHECK(rows[i].task == pi4.rows[i].name);
    CHECK(rows[i].budget_instr == doctest::Approx(pi4.rows[i].budget_us * 1e-6 * pi4.instructions_per_s));
  }
  const InstructionBudget* detect = loom::host::find_budget(rows, "pi4", "detect");
  REQUIRE(detect != nullptr);
  CHECK(detect->budget_instr == doctest::Approx(20000 * 1e-6 * 1.5e9));
  CHECK(loom::host::find_budget(rows, "pi5", "detect") == nullptr);
  // A 30 Hz frame less 10 % and the scheduler's 100 us, at 1.5e9 instructions/s.
  CHECK(loom::host::frame_allowance_instr(pi4) == doctest::Approx((30000 - 100) * 1e-6 * 1.5e9).epsilon(1e-4));
  // The workstation is no instruction target.
  CHECK(loom::host::budgets_of_profile(loom::fw::board_profile(loom::fw::BoardId::kWorkstation)).empty());
}

TEST_CASE("budget-check baseline: written and read back the same; the callgrind dump's summary and task") {
  std::vector<TaskInstructions> written = {counts(1234567, 2345678), counts(10, 20, 16)};
  written[1].task = "log";
  const std::string path = write_temp(loom::host::format_instruction_baseline(written, 24));
  std::vector<loom::host::BaselineRow> read;
  std::string error;
  REQUIRE(loom::host::read_instruction_baseline(path, &read, &error));
  std::remove(path.c_str());
  REQUIRE(read.size() == 2);
  CHECK(read[0].counts.mean_instr == 1234567);
  CHECK(read[0].counts.max_instr == 2345678);
  CHECK(read[1].counts.task == "log");
  CHECK(read[1].counts.runs == 16);
  CHECK(read[1].frames_per_set == 24);
  CHECK(read[1].counts.profile == "pi4");
  // An unknown board or task is refused with its line.
  const std::string header = "profile,width_px,height_px,task,frames_per_set,runs,mean_instr,max_instr\n";
  std::string bad = write_temp(header + "pi9,320,240,detect,12,24,1,2\n");
  CHECK_FALSE(loom::host::read_instruction_baseline(bad, &read, &error));
  CHECK(error.find(":2: profile 'pi9'") != std::string::npos);
  std::remove(bad.c_str());
  bad = write_temp(header + "pi4,320,240,detekt,12,24,1,2\n");
  CHECK_FALSE(loom::host::read_instruction_baseline(bad, &read, &error));
  CHECK(error.find("task 'detekt'") != std::string::npos);
  std::remove(bad.c_str());

  std::string task;
  std::uint64_t instructions = 0;
  CHECK(loom::host::parse_callgrind_dump("# callgrind format\ndesc: Trigger: Client Request: budget-task motion\n"
                                         "events: Ir\nsummary: 987654\n",
                                         &task, &instructions));
  CHECK(task == "motion");
  CHECK(instructions == 987654);
  CHECK_FALSE(loom::host::parse_callgrind_dump("desc: Trigger: Program termination\n", &task, &instructions));
}
