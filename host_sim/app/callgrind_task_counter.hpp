// Per-task instruction counts from callgrind (valgrind --tool=callgrind),
// for `loom_sim budget-check` (docs/timing-budget.md, "Instruction budgets").
//
// Method: the workload runs under callgrind with --collect-atstart=no.
// CallgrindTaskCounter, a fw::TaskRunObserver, switches collection on just
// before a task's function and off just after it, then dumps: callgrind
// writes one file per run, <out>.<n>, whose "summary:" line is that run's
// instruction count (Ir) and whose "desc: Trigger: Client Request:" line
// names the task. read_callgrind_task_runs() gathers them afterwards.
// Outside valgrind the client requests are a few no-op instructions.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/scheduler.hpp"

namespace loom::host {

// True when built with <valgrind/callgrind.h> (LOOM_HAVE_CALLGRIND_H).
bool callgrind_requests_built();
// True when this process runs under valgrind.
bool running_under_valgrind();

class CallgrindTaskCounter final : public fw::TaskRunObserver {
 public:
  void before_task(std::size_t task_index, const char* task_name) override;
  void after_task(std::size_t task_index, const char* task_name) override;
};

// One dumped run: the task's name and its instructions.
struct CallgrindRun {
  std::string task;
  std::uint64_t instructions = 0;
};

// The prefix of every dump's trigger text: "budget-task <name>".
inline constexpr const char* kCallgrindTaskTag = "budget-task ";

// Reads <out_file>.1, .2, ... until one is missing; the runs in dump order
// (dumps without the task tag are ignored). False with the file and the
// reason for an unreadable dump or one without a summary line.
bool read_callgrind_task_runs(const std::string& out_file, std::vector<CallgrindRun>* runs, std::string* error);

// The summary line ("summary: N") and the trigger's task of one dump's text;
// false when the text has no summary line. *task is "" without the tag.
bool parse_callgrind_dump(const std::string& text, std::string* task, std::uint64_t* instructions);

}  // namespace loom::host
