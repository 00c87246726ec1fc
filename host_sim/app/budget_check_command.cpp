// See budget_check_command.hpp.
#include "host_sim/app/budget_check_command.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "firmware/board_profiles.hpp"
#include "host_sim/app/budget_workload.hpp"
#include "host_sim/app/callgrind_task_counter.hpp"
#include "host_sim/app/instruction_budget.hpp"
#include "host_sim/app/opencv_dispatch_pin.hpp"
#include "host_sim/app/temp_folder.hpp"
#include "host_sim/replay/output_files.hpp"
#include "host_sim/scoring/csv_fields.hpp"
#include "host_sim/sitl/flight_binary.hpp"

namespace loom::host {

namespace {

// The boards the gate holds by default (docs/timing-budget.md, "Board
// profiles"): the slowest at 320x240 and the one that runs 640x480 on every frame.
constexpr const char* kDefaultProfiles = "pi4,pi5";

constexpr OptionSpec kOptions[] = {
    int_option("--frames", 2, 1000, "frames", "frames per rendered set (approach, intruders) for each board"),
    text_option("--profile", "board profiles, comma-separated (firmware/board_profiles.hpp; default pi4,pi5)"),
    text_option("--baseline", "the baseline CSV"),
    flag_option("--update-baseline", "rewrite the baseline with this run's counts"),
    text_option("--gate", "budget (default: every task and frame within budget) or baseline (nothing worse than the "
                          "baseline; its misses reported)"),
    text_option("--valgrind", "the valgrind executable"),
    int_option("--jobs", 1, 2, "processes", "boards counted at the same time"),
    text_option("--keep", "a new folder to keep the rendered sets and the callgrind dumps in"),
    // Internal: one board's workload, run by budget-check under callgrind.
    flag_option("--workload", "internal: run one board's workload under callgrind"),
    text_option("--dir", "internal: the workload's folder (rendered sets, outputs)"),
};

int fail(const std::string& why, int status) { return command_error("budget-check", why, status); }

std::string size_name(const fw::BoardProfile& b) {
  return std::string(b.name) + " (" + std::to_string(b.width_px) + "x" + std::to_string(b.height_px) + ", " +
         std::to_string(static_cast<int>(b.camera_rate_hz)) + " Hz)";
}

BudgetWorkloadSpec workload_of(const fw::BoardProfile& b, int frames) {
  BudgetWorkloadSpec spec;
  spec.board = b.id;
  spec.width_px = b.width_px;
  spec.height_px = b.height_px;
  spec.frame_rate_hz = b.camera_rate_hz;
  spec.frames_per_set = frames;
  return spec;
}

// "pi4,pi5" into profiles; false naming the first unknown or instruction-less one.
bool parse_profiles(const std::string& text, std::vector<const fw::BoardProfile*>* out, std::string* error) {
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string name = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const fw::BoardProfile* b = fw::find_board_profile(name.c_str());
    if (b == nullptr) {
      *error = "--profile: '" + name + "' is not one of " + fw::kBoardProfileChoices;
      return false;
    }
    if (!(b->instructions_per_s > 0)) {
      *error = "--profile: " + name + " has no instructions per second (" + b->instructions_source + ")";
      return false;
    }
    for (const fw::BoardProfile* seen : *out)
      if (seen == b) {
        *error = "--profile: " + name + " given twice";
        return false;
      }
    out->push_back(b);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return true;
}

// The child: the workload with the counter installed.
int run_workload(const CliArgs& args) {
  if (!callgrind_requests_built())
    return fail("built without <valgrind/callgrind.h> (install valgrind and configure again)", 1);
  if (!running_under_valgrind())
    return fail("--workload runs under valgrind --tool=callgrind only (budget-check starts it)", 2);
  const fw::BoardProfile* board = fw::find_board_profile(args.get("--profile", "").c_str());
  if (board == nullptr) return fail("--workload needs one --profile", 2);
  std::string dispatched;
  if (!opencv_dispatch_at_baseline(&dispatched))
    return fail("OpenCV under callgrind still dispatches to " + dispatched + " (" + kOpenCvDispatchEnv +
                    " not set by budget-check?): the counts would depend on the counting host",
                1);
  const BudgetWorkloadSpec spec = workload_of(*board, args.get_int("--frames", 30));
  const std::string dir = args.get("--dir", "");
  if (dir.empty()) return fail("--workload needs --dir", 2);
  CallgrindTaskCounter counter;
  std::string error;
  if (!run_budget_workload(spec, dir, &counter, &error)) return fail(error, 1);
  return 0;
}

std::string self_executable() {
  char path[4096];
  const ssize_t n = ::readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) return "";
  path[n] = '\0';
  return path;
}

// One board: render the sets (natively), start the workload under callgrind.
struct SizeRun {
  const fw::BoardProfile* board = nullptr;
  std::string dir;
  sitl::ChildProcess child;
  bool started = false;
};

bool start_size(const std::string& valgrind, const std::string& self, int frames, SizeRun* run, std::string* error) {
  const BudgetWorkloadSpec spec = workload_of(*run->board, frames);
  if (::mkdir(run->dir.c_str(), 0755) != 0) {
    *error = "cannot create " + run->dir;
    return false;
  }
  if (!render_budget_sets(spec, run->dir, error)) return false;
  const std::vector<std::string> args = {"--tool=callgrind",
                                         "--collect-atstart=no",
                                         "--dump-instr=no",
                                         "--dump-line=no",
                                         "--callgrind-out-file=" + run->dir + "/callgrind.out",
                                         "--log-file=" + run->dir + "/valgrind.log",
                                         self,
                                         "budget-check",
                                         "--workload",
                                         "--profile",
                                         run->board->name,
                                         "--frames",
                                         std::to_string(frames),
                                         "--dir",
                                         run->dir};
  run->started = run->child.start(valgrind, args, error);
  return run->started;
}

std::string wait_for(sitl::ChildProcess* child) {
  std::string how;
  while (!child->exited(&how)) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return how;
}

// Per task of the board's table (in table order): runs, mean and max of the dumps.
std::vector<TaskInstructions> summarise(const fw::BoardProfile& board, const std::vector<CallgrindRun>& runs) {
  std::vector<TaskInstructions> out;
  for (std::size_t i = 0; i < board.row_count; ++i) {
    const fw::TaskRow& row = board.rows[i];
    TaskInstructions t;
    t.profile = board.name;
    t.width_px = board.width_px;
    t.height_px = board.height_px;
    t.task = row.name;
    double total = 0;
    for (const CallgrindRun& r : runs) {
      if (r.task != t.task) continue;
      ++t.runs;
      total += static_cast<double>(r.instructions);
      t.max_instr = std::max(t.max_instr, static_cast<double>(r.instructions));
    }
    t.mean_instr = t.runs > 0 ? total / t.runs : 0;
    out.push_back(t);
  }
  return out;
}

std::string verdict_text(const BudgetVerdict& v, BudgetGate gate) {
  if (!v.ran) return "FAIL: did not run";
  std::string text;
  const bool reported_miss = gate == BudgetGate::kBaseline && v.known_miss();
  if (v.over_budget && !reported_miss) text += v.known_miss() ? " over budget (as the baseline);" : " over budget;";
  if (v.above_baseline) text += " >5% above baseline;";
  if (v.runs_differ) text += " runs differ from baseline;";
  if (text.empty()) {
    if (reported_miss) return "over budget, as the baseline (a known miss; --gate baseline)";
    return v.has_baseline ? "ok" : "ok (no baseline)";
  }
  return "FAIL:" + text.substr(0, text.size() - 1);
}

// The fullest frame of the cycle in instructions: per frame index of the
// timetable's cycle, the sum of the due tasks' longest runs (each task's
// worst run assumed on every frame it is due: an upper bound).
struct FullestFrame {
  double mean_instr = 0;  // the due tasks' means on that frame
  double max_instr = 0;   // their longest runs
  int frame = 0;
  int cycle_frames = 0;
};

FullestFrame fullest_frame(const fw::BoardProfile& board, const std::vector<TaskInstructions>& counts) {
  FullestFrame f;
  f.cycle_frames = fw::check_timetable(board.rows, board.row_count, board.camera_rate_hz).cycle_frames;
  for (int frame = 0; frame < f.cycle_frames; ++frame) {
    double sum_max = 0, sum_mean = 0;
    for (std::size_t i = 0; i < board.row_count; ++i) {
      const fw::TaskRow& row = board.rows[i];
      if (!fw::due_on_frame(row, frame)) continue;
      for (const TaskInstructions& c : counts)
        if (c.task == row.name) {
          sum_max += c.max_instr;
          sum_mean += c.mean_instr;
        }
    }
    if (sum_max > f.max_instr) {
      f.max_instr = sum_max;
      f.mean_instr = sum_mean;
      f.frame = frame;
    }
  }
  return f;
}

// The fullest frame against the board's frame allowance; with --gate
// baseline an over-full frame fails only when the baseline's fullest frame
// fitted. `baseline_counts`: the baseline's rows of this board (may be empty).
bool print_whole_frame(const fw::BoardProfile& board, const std::vector<TaskInstructions>& counts,
                       const std::vector<TaskInstructions>& baseline_counts, BudgetGate gate) {
  const FullestFrame now = fullest_frame(board, counts);
  const double allowance = frame_allowance_instr(board);
  const bool over = now.max_instr > allowance;
  const bool baseline_over = !baseline_counts.empty() && fullest_frame(board, baseline_counts).max_instr > allowance;
  const bool ok = !over || (gate == BudgetGate::kBaseline && baseline_over);
  const char* verdict = !over ? "ok"
                        : ok  ? "over the frame, as the baseline (a known miss; --gate baseline)"
                              : "FAIL: over the frame";
  std::printf("%-8s %5s %13.0f %13.0f %13.0f %9.1f  %s (frame %d of its %d-frame cycle: the due tasks' means, "
              "their longest runs, the frame's allowance)\n",
              "frame", "", now.mean_instr, now.max_instr, allowance, 100.0 * (allowance - now.max_instr) / allowance,
              verdict, now.frame, now.cycle_frames);
  return ok;
}

// Prints one board's table; false when a task or the frame fails the gate.
bool print_size(const fw::BoardProfile& board, const std::vector<TaskInstructions>& counts,
                const std::vector<InstructionBudget>& budgets, const std::vector<BaselineRow>& baseline,
                BudgetGate gate) {
  std::printf("\n%s: instructions per run (x86-64, callgrind Ir; %s, %.3g instructions/s: %s)\n",
              size_name(board).c_str(), board.board, board.instructions_per_s, board.instructions_source);
  std::printf("%-8s %5s %13s %13s %13s %9s %13s %8s %13s %8s  %s\n", "task", "runs", "mean_instr", "max_instr",
              "budget_instr", "margin_%", "base_max", "d_max_%", "base_mean", "d_mean_%", "verdict");
  bool ok = true;
  std::vector<TaskInstructions> baseline_counts;
  for (const TaskInstructions& c : counts) {
    const InstructionBudget* b = find_budget(budgets, board.name, c.task);
    const BaselineRow* base = find_baseline(baseline, board.name, c.task);
    if (base != nullptr) baseline_counts.push_back(base->counts);
    const BudgetVerdict v = judge_task(c, *b, base != nullptr ? &base->counts : nullptr);
    ok = ok && v.ok(gate);
    char base_max[32] = "-", base_mean[32] = "-", d_max[32] = "-", d_mean[32] = "-";
    if (base != nullptr) {
      std::snprintf(base_max, sizeof base_max, "%.0f", base->counts.max_instr);
      std::snprintf(base_mean, sizeof base_mean, "%.0f", base->counts.mean_instr);
      std::snprintf(d_max, sizeof d_max, "%+.2f", v.max_change_pct);
      std::snprintf(d_mean, sizeof d_mean, "%+.2f", v.mean_change_pct);
    }
    std::printf("%-8s %5d %13.0f %13.0f %13.0f %9.1f %13s %8s %13s %8s  %s\n", c.task.c_str(), c.runs, c.mean_instr,
                c.max_instr, b->budget_instr, v.margin_pct, base_max, d_max, base_mean, d_mean,
                verdict_text(v, gate).c_str());
  }
  if (baseline_counts.size() != counts.size()) baseline_counts.clear();  // a partial baseline says nothing of the frame
  return print_whole_frame(board, counts, baseline_counts, gate) && ok;
}

}  // namespace

int run_budget_check_command(const CliArgs& args, const char* budgets_dir) {
  const std::string bad = args.check({kOptions});
  if (!bad.empty()) return fail(bad, 2);
  if (args.has("--workload")) return run_workload(args);

  const auto started = std::chrono::steady_clock::now();
  const int frames = args.get_int("--frames", kDefaultBudgetFramesPerSet);
  const std::string baseline_path =
      args.get("--baseline", (std::string(budgets_dir) + "/instruction_baseline.csv").c_str());
  const bool update = args.has("--update-baseline");
  const std::string valgrind = args.get("--valgrind", "/usr/bin/valgrind");
  const int jobs = args.get_int("--jobs", 1);
  BudgetGate gate = BudgetGate::kBudget;
  if (!parse_budget_gate(args.get("--gate", "budget"), &gate))
    return fail("--gate '" + args.get("--gate", "") + "': takes budget or baseline", 2);

  std::string error;
  std::vector<const fw::BoardProfile*> boards;
  if (!parse_profiles(args.get("--profile", kDefaultProfiles), &boards, &error)) return fail(error, 2);
  std::vector<InstructionBudget> budgets;
  for (const fw::BoardProfile* b : boards) {
    const std::vector<InstructionBudget> rows = budgets_of_profile(*b);
    budgets.insert(budgets.end(), rows.begin(), rows.end());
  }
  std::vector<BaselineRow> baseline;
  if (!update) {
    if (!read_instruction_baseline(baseline_path, &baseline, &error))
      return fail(error + " (--update-baseline writes one)", 2);
    for (const BaselineRow& b : baseline)
      if (b.frames_per_set != frames)
        return fail(baseline_path + ": measured with --frames " + std::to_string(b.frames_per_set) +
                        ", this run has --frames " + std::to_string(frames) + " (counts over other frames differ)",
                    2);
  }
  if (!callgrind_requests_built())
    return fail("this loom_sim was built without <valgrind/callgrind.h>: install valgrind and configure again", 1);
  if (!sitl::check_executable(valgrind, &error)) return fail("--valgrind: " + error + " (apt-get install valgrind)", 2);
  const std::string self = self_executable();
  TempFolder temp("loom-budget");
  const std::string keep = args.get("--keep", "");
  if (!keep.empty() && ::mkdir(keep.c_str(), 0755) != 0)
    return fail("--keep " + keep + ": cannot create it (it must not exist yet)", 2);
  const std::string work = keep.empty() ? temp.path() : keep;
  if (self.empty() || !temp.ok()) return fail("cannot find /proc/self/exe or create a folder in /tmp", 1);

  std::printf("budget-check: %d frames per set (rendered approach + intruders, procedural textures) for each board, "
              "under %s --tool=callgrind\n",
              frames, valgrind.c_str());
  // OpenCV's kernels at their SSE2 baseline in the workload (opencv_dispatch_pin.hpp).
  const std::string pinned = opencv_dispatch_features_above_baseline();
  if (!pinned.empty() && ::setenv(kOpenCvDispatchEnv, pinned.c_str(), 1) != 0)
    return fail(std::string("cannot set ") + kOpenCvDispatchEnv, 1);
  std::printf("OpenCV's kernels counted at its 128-bit SSE2 baseline, as a board's NEON (%s=%s)\n", kOpenCvDispatchEnv,
              pinned.empty() ? "(nothing above SSE2 here)" : pinned.c_str());
  std::vector<SizeRun> runs(boards.size());
  for (std::size_t i = 0; i < boards.size(); ++i) {
    runs[i].board = boards[i];
    runs[i].dir = work + "/" + boards[i]->name;
  }
  std::vector<TaskInstructions> all_counts;
  bool all_ok = true;
  // Start up to `jobs` sizes, then collect each in order.
  std::size_t next = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    while (next < runs.size() && next < i + static_cast<std::size_t>(jobs)) {
      if (!start_size(valgrind, self, frames, &runs[next], &error))
        return fail(size_name(*runs[next].board) + ": " + error, 1);
      ++next;
    }
    const std::string how = wait_for(&runs[i].child);
    if (how != "exit status 0") {
      std::string log;
      std::string log_error;
      if (read_text_file(runs[i].dir + "/valgrind.log", &log, &log_error) && log.size() > 3000)
        log = "..." + log.substr(log.size() - 3000);
      std::fprintf(stderr, "%s", log.c_str());
      return fail(size_name(*runs[i].board) + ": the workload under callgrind ended with " + how +
                      " (valgrind's log above)",
                  1);
    }
    std::vector<CallgrindRun> task_runs;
    if (!read_callgrind_task_runs(runs[i].dir + "/callgrind.out", &task_runs, &error)) return fail(error, 1);
    const std::vector<TaskInstructions> counts = summarise(*runs[i].board, task_runs);
    all_ok = print_size(*runs[i].board, counts, budgets, baseline, gate) && all_ok;
    all_counts.insert(all_counts.end(), counts.begin(), counts.end());
  }
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (update) {
    if (!write_text_file(baseline_path, format_instruction_baseline(all_counts, frames), &error)) return fail(error, 1);
    std::printf("\nbaseline written: %s\n", baseline_path.c_str());
  }
  std::printf("\nbudget-check: %s in %.0f s (--gate %s; budgets: the boards' timetables, firmware/board_profiles.hpp; "
              "baseline %s)\n",
              all_ok ? "PASS" : "FAIL", elapsed_s, to_string(gate), update ? "rewritten" : baseline_path.c_str());
  return all_ok ? 0 : 1;
}

}  // namespace loom::host
