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
  b.width_px = 320;
  b.height_px = 240;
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

TEST_CASE("budget-check files: the committed budgets match the task table; bad rows are named with their line") {
  std::vector<InstructionBudget> rows;
  std::string error;
  REQUIRE(loom::host::read_instruction_budgets(LOOM_SOURCE_DIR "/host_sim/budgets/instruction_budgets.csv", &rows,
                                               &error));
  CHECK(loom::host::check_budgets_match_task_table(rows, {320, 640}, {240, 480}, "budgets", &error));
  CHECK(rows.size() == 2 * loom::fw::kTaskCount);

  const std::string header = "width_px,height_px,task,time_budget_us,target_instr_per_s,budget_instr\n";
  rows.clear();
  std::string path = write_temp(header + "320,240,detect,30000,1500000000,-4\n");
  CHECK_FALSE(loom::host::read_instruction_budgets(path, &rows, &error));
  CHECK(error.find(":2: budget_instr '-4'") != std::string::npos);
  std::remove(path.c_str());
  path = write_temp(header + "320,240,detekt,30000,1500000000,45000000\n");
  CHECK_FALSE(loom::host::read_instruction_budgets(path, &rows, &error));
  CHECK(error.find("task 'detekt' is not in firmware/task_table.hpp") != std::string::npos);
  std::remove(path.c_str());
  // A stale time budget (the task table says 30000 us).
  rows.clear();
  path = write_temp(header + "320,240,detect,25000,1500000000,37500000\n");
  REQUIRE(loom::host::read_instruction_budgets(path, &rows, &error));
  CHECK_FALSE(loom::host::check_budgets_match_task_table(rows, {320}, {240}, path, &error));
  std::remove(path.c_str());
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

  std::string task;
  std::uint64_t instructions = 0;
  CHECK(loom::host::parse_callgrind_dump("# callgrind format\ndesc: Trigger: Client Request: budget-task motion\n"
                                         "events: Ir\nsummary: 987654\n",
                                         &task, &instructions));
  CHECK(task == "motion");
  CHECK(instructions == 987654);
  CHECK_FALSE(loom::host::parse_callgrind_dump("desc: Trigger: Program termination\n", &task, &instructions));
}
