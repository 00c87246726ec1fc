// Encounters split into shards and merged are the encounters
// (docs/closed-loop.md, "Sharding and merging"): 3 encounters flown whole
// and as 3 shards flown side by side (forked, as a batch scheduler would
// run them) give the same encounters.csv but
// for its last column, plan_overruns (the plan runs over budget by the
// host timer, which the host's load moves: it is each shard's host's), the
// same plots of encounter 0 and event logs byte for byte, and the same
// report but for its host timings.
#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <functional>
#include <string>
#include <vector>

#include "host_sim/app/encounters_command.hpp"
#include "host_sim/app/merge_command.hpp"
#include "host_sim/app/shard_manifest.hpp"
#include "tests/support/emulation.hpp"
#include "tests/support/folder_files.hpp"
#include "tests/support/stdout_capture.hpp"
#include "tests/support/temp_folder.hpp"

namespace {

using loom::test::file_bytes;
using loom::test::lines_of;

// The command's exit status into *status, its stdout answered.
std::string run(const std::string& command, const std::vector<std::string>& options, int* status) {
  const loom::host::StoredCommandLine line(command, options);
  return loom::test::stdout_of([&] {
    *status = command == "merge" ? loom::host::run_merge_command(line.args())
                                 : loom::host::run_encounters_command(line.args(), LOOM_DATA_DIR);
  });
}

// Runs each call in a child process, all at once; the calls' exit statuses.
std::vector<int> side_by_side(const std::vector<std::function<int()>>& calls) {
  std::fflush(stdout);
  std::vector<pid_t> children;
  for (const std::function<int()>& call : calls) {
    const pid_t child = ::fork();
    if (child == 0) ::_exit(call());
    children.push_back(child);
  }
  std::vector<int> statuses;
  for (pid_t child : children) {
    int status = 0;
    statuses.push_back(child > 0 && ::waitpid(child, &status, 0) == child && WIFEXITED(status) ? WEXITSTATUS(status)
                                                                                              : -1);
  }
  return statuses;
}

// encounters.csv with its last column (plan_overruns) dropped; each dropped value a count.
std::string without_plan_overruns(const std::string& csv) {
  std::string out;
  for (const std::string& line : lines_of(csv)) {
    const std::size_t comma = line.rfind(',');
    const std::string last = line.substr(comma + 1);
    CHECK((last == "plan_overruns" || (!last.empty() && last.find_first_not_of("0123456789") == std::string::npos)));
    out += line.substr(0, comma) + "\n";
  }
  return out;
}

// The report's lines of the run's figures: the success table and the
// policies' table (the first line's wall time, the plan task's times, the
// note and the folders named are the host's or the run's place).
std::vector<std::string> figure_lines(const std::string& report) {
  std::vector<std::string> kept;
  bool on = false;
  for (const std::string& l : lines_of(report)) {
    if (l.rfind("success (goal in time", 0) == 0) on = true;
    if (l.rfind("plan task (full decision", 0) == 0) on = false;
    if (on) kept.push_back(l);
  }
  return kept;
}

}  // namespace

TEST_CASE("shard merge: encounters as 3 shards merge into the encounters but for the host's plan timings") {
  if (loom::test::reduced_data_run()) {
    MESSAGE("reduced run (qemu, sanitizers or LOOM_REDUCED_RUN): skipped, 24 closed-loop flights; the host build runs it");
    return;
  }
  loom::test::TempFolder root;
  REQUIRE(root.ok());
  const std::vector<std::string> options = {"--n 3", "--seed 1", "--events"};
  int status = -1;
  std::vector<std::string> o = options;
  o.insert(o.end(), {"--out " + root.file("A"), "--jobs 2"});
  const std::string whole = run("encounters", o, &status);
  REQUIRE(status == 0);
  std::vector<std::string> shards;
  std::vector<std::function<int()>> calls;
  for (int k = 1; k <= 3; ++k) {
    shards.push_back(root.file("B" + std::to_string(k)));
    std::vector<std::string> shard = options;
    shard.insert(shard.end(), {"--out " + shards.back(), "--jobs 1", "--shard " + std::to_string(k) + "/3"});
    calls.push_back([shard] {
      int s = -1;
      run("encounters", shard, &s);
      return s;
    });
  }
  CHECK(side_by_side(calls) == std::vector<int>{0, 0, 0});
  std::vector<std::string> merge_words = {"--out " + root.file("M")};
  merge_words.insert(merge_words.end(), shards.begin(), shards.end());
  const std::string merged = run("merge", merge_words, &status);
  REQUIRE(status == 0);

  const std::string a = root.file("A"), m = root.file("M");
  const std::vector<std::string> files = loom::test::files_under(a);
  CHECK(files == loom::test::files_under(m));
  CHECK(files.size() == 1 + 3 + 12);  // encounters.csv, encounter 0's plots, 3 x 4 event logs
  for (const std::string& f : files)
    if (f != "encounters.csv") CHECK_MESSAGE(file_bytes(a + "/" + f) == file_bytes(m + "/" + f), f, " differs");
  const std::string csv = file_bytes(a + "/encounters.csv");
  CHECK(lines_of(csv).size() == 1 + 3 * 4);
  CHECK(without_plan_overruns(csv) == without_plan_overruns(file_bytes(m + "/encounters.csv")));
  // The report: the figures the same, the last line's too but its plan times; the merge says what it is.
  CHECK(figure_lines(whole).size() == 22);  // the two tables, their headings and blank lines
  CHECK(figure_lines(whole) == figure_lines(merged));
  const std::string last_whole = lines_of(whole).back(), last_merged = lines_of(merged).back();
  CHECK(last_whole.substr(0, last_whole.find(" plan_p50_ms=")) == last_merged.substr(0, last_merged.find(" plan_p50_ms=")));
  CHECK(last_merged.rfind("encounters=3 ", 0) == 0);
  CHECK(merged.find("merged by loom_sim merge from 3 shards") != std::string::npos);
}
