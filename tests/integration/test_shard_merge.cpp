// A run split into shards and merged is the run (docs/closed-loop.md,
// "Sharding and merging"): a small campaign flown whole and as 4 shards
// gives the same flights.csv, obstacles.csv, plots and scenarios byte for
// byte and the same summary but for its host timings; merge refuses a set
// with a shard missing or twice, a shard of another seed, a truncated or
// garbled file, and writes nothing then. The same for a fault campaign and
// a frontal evaluation. (Encounters: test_shard_merge_encounters.cpp.)
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "host_sim/app/campaign_command.hpp"
#include "host_sim/app/fault_campaign_command.hpp"
#include "host_sim/app/frontal_eval_command.hpp"
#include "host_sim/app/merge_command.hpp"
#include "host_sim/app/shard_manifest.hpp"
#include "tests/support/emulation.hpp"
#include "tests/support/folder_files.hpp"
#include "tests/support/temp_folder.hpp"

namespace {

using loom::test::file_bytes;
using loom::test::files_under;
using loom::test::lines_of;

int run(const std::string& command, const std::vector<std::string>& options) {
  const loom::host::StoredCommandLine line(command, options);
  const loom::host::CliArgs args = line.args();
  if (command == "campaign") return loom::host::run_campaign_command(args, LOOM_DATA_DIR);
  if (command == "fault-campaign") return loom::host::run_fault_campaign_command(args, LOOM_DATA_DIR);
  if (command == "frontal-eval") return loom::host::run_frontal_eval_command(args, LOOM_DATA_DIR);
  return loom::host::run_merge_command(args);
}

int merge(const std::string& out, const std::vector<std::string>& dirs) {
  std::vector<std::string> words = {"--out " + out};
  words.insert(words.end(), dirs.begin(), dirs.end());
  return run("merge", words);
}

// The whole run into `whole`, then each shard K/N into shards[K-1] and
// their merge into `merged`; every command succeeds.
void run_and_merge(const std::string& command, const std::vector<std::string>& options, int n, const std::string& whole,
                   const std::vector<std::string>& shards, const std::string& merged) {
  std::vector<std::string> o = options;
  o.push_back("--out " + whole);
  REQUIRE(run(command, o) == 0);
  for (int k = 1; k <= n; ++k) {
    o = options;
    o.push_back("--out " + shards[std::size_t(k - 1)]);
    o.push_back("--shard " + std::to_string(k) + "/" + std::to_string(n));
    REQUIRE(run(command, o) == 0);
    CHECK(loom::test::exists(shards[std::size_t(k - 1)] + "/shard.manifest"));
  }
  REQUIRE(merge(merged, shards) == 0);
}

// The two folders hold the same files, byte for byte, but those in `except`.
void check_same_files(const std::string& a, const std::string& b, const std::vector<std::string>& except) {
  const std::vector<std::string> files = files_under(a);
  CHECK(files == files_under(b));
  for (const std::string& f : files) {
    if (std::find(except.begin(), except.end(), f) != except.end()) continue;
    CHECK_MESSAGE(file_bytes(a + "/" + f) == file_bytes(b + "/" + f), f, " differs");
  }
}

// The first line where a and b differ, for the failure's message.
std::string first_difference(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  for (std::size_t i = 0; i < a.size() || i < b.size(); ++i) {
    const std::string la = i < a.size() ? a[i] : "<none>", lb = i < b.size() ? b[i] : "<none>";
    if (la != lb) return "line " + std::to_string(i + 1) + ": '" + la + "' against '" + lb + "'";
  }
  return "";
}

// The text's lines, those `host` takes dropped (the host's timings) and
// the blank ones (a merge's note brings its own).
std::vector<std::string> run_lines(const std::string& text, bool (*host)(const std::string& line, bool* in_block)) {
  std::vector<std::string> kept;
  bool in_block = false;
  for (const std::string& l : lines_of(text))
    if (!host(l, &in_block) && !l.empty()) kept.push_back(l);
  return kept;
}

// A column of a CSV dropped (the host's wall time of each flight).
std::string without_column(const std::string& csv, std::size_t column) {
  std::string out;
  for (const std::string& line : lines_of(csv)) {
    std::size_t start = 0;
    for (std::size_t c = 0; c < column && start != std::string::npos; ++c) start = line.find(',', start) + 1;
    const std::size_t end = line.find(',', start);
    out += line.substr(0, start) + (end == std::string::npos ? "" : line.substr(end + 1)) + "\n";
  }
  return out;
}

// campaign summary.txt: the task table, the merge's note and the totals
// line (wall_s, jobs, simulated_fps, ms per frame) are the host's.
bool campaign_host_line(const std::string& l, bool* in_block) {
  if (l.rfind("Firmware tasks over the campaign", 0) == 0) *in_block = true;
  if (*in_block && l.empty()) *in_block = false;
  return *in_block || l.rfind("merged by loom_sim merge", 0) == 0 || l.rfind("flights=", 0) == 0;
}

// True, saying so, in a reduced run (qemu, sanitizers, LOOM_REDUCED_RUN):
// the host build runs the flights.
bool reduced_run(const char* work) {
  if (!loom::test::reduced_data_run()) return false;
  MESSAGE("reduced run (qemu, sanitizers or LOOM_REDUCED_RUN): skipped, " << work << "; the host build runs it");
  return true;
}

}  // namespace

TEST_CASE("shard merge: a campaign as 4 shards merges into the campaign, byte for byte but its host timings") {
  if (reduced_run("14 closed-loop flights")) return;
  loom::test::TempFolder root;
  REQUIRE(root.ok());
  // 6 flights at 5 Hz in blocks of 1, 2, 1 and 2: both environments, straight and hover flights; the
  // plotted flights (0 indoors, 1 outdoors) are shard 1's and shard 2's.
  const std::vector<std::string> options = {"--flights 6", "--seed 7101", "--fps 5", "--jobs 2"};
  const std::vector<std::string> shards = {root.file("B1"), root.file("B2"), root.file("B3"), root.file("B4")};
  run_and_merge("campaign", options, 4, root.file("A"), shards, root.file("M"));
  const std::string a = root.file("A"), m = root.file("M");
  CHECK(file_bytes(a + "/flights.csv") == file_bytes(m + "/flights.csv"));
  CHECK(file_bytes(a + "/obstacles.csv") == file_bytes(m + "/obstacles.csv"));
  CHECK(lines_of(file_bytes(a + "/flights.csv")).size() == 7);
  CHECK(loom::test::exists(shards[1] + "/outdoor_top.svg"));  // the outdoor plot came from shard 2
  CHECK_FALSE(loom::test::exists(shards[0] + "/outdoor_top.svg"));
  CHECK(files_under(a + "/flights").size() == 2);  // the two plotted flights' scenarios
  check_same_files(a, m, {"summary.txt"});
  const std::string sa = file_bytes(a + "/summary.txt"), sm = file_bytes(m + "/summary.txt");
  CHECK_MESSAGE(run_lines(sa, campaign_host_line) == run_lines(sm, campaign_host_line),
                first_difference(run_lines(sa, campaign_host_line), run_lines(sm, campaign_host_line)));
  CHECK(lines_of(sa).back() == lines_of(sm).back());  // detection_accuracy=... avoidance_success=...
  CHECK(sm.find("merged by loom_sim merge from 4 shards") != std::string::npos);
  const std::string totals = "flights=6 errors=0 frames=";
  CHECK(sa.substr(sa.find(totals), sa.find(" wall_s=", sa.find(totals)) - sa.find(totals)) ==
        sm.substr(sm.find(totals), sm.find(" wall_s=", sm.find(totals)) - sm.find(totals)));

  // Refused, nothing written: a shard missing, a shard twice, a shard of another seed.
  const std::string refused = root.file("refused");
  CHECK(merge(refused, {shards[0], shards[1], shards[3]}) == 1);
  CHECK(merge(refused, {shards[0], shards[1], shards[1], shards[2], shards[3]}) == 1);
  REQUIRE(run("campaign", {"--flights 6", "--seed 7102", "--fps 5", "--jobs 2", "--out " + root.file("C2"),
                           "--shard 2/4"}) == 0);
  CHECK(merge(refused, {shards[0], root.file("C2"), shards[2], shards[3]}) == 1);
  // ... and one whose files were cut or garbled after its run.
  REQUIRE(loom::test::copy_folder(shards[2], root.file("T3")));
  CHECK(merge(root.file("M2"), {shards[0], shards[1], root.file("T3"), shards[3]}) == 0);  // the copy whole: fine
  const std::string flights = file_bytes(root.file("T3") + "/flights.csv");
  REQUIRE(loom::test::write_bytes(root.file("T3") + "/flights.csv", flights.substr(0, flights.size() - 7)));
  CHECK(merge(refused, {shards[0], shards[1], root.file("T3"), shards[3]}) == 1);
  REQUIRE(loom::test::write_bytes(root.file("T3") + "/flights.csv", std::string(flights.size(), '\x7f')));
  CHECK(merge(refused, {shards[0], shards[1], root.file("T3"), shards[3]}) == 1);
  CHECK_FALSE(loom::test::exists(refused));
  // A shard into a folder that is not new: refused before it flies.
  CHECK(run("campaign", {"--flights 6", "--seed 7101", "--fps 5", "--out " + shards[0], "--shard 1/4"}) == 1);
}

TEST_CASE("shard merge: a fault campaign as 3 shards merges into the campaign but its wall times") {
  if (reduced_run("24 fault flights")) return;
  loom::test::TempFolder root;
  REQUIRE(root.ok());
  const std::vector<std::string> shards = {root.file("B1"), root.file("B2"), root.file("B3")};
  run_and_merge("fault-campaign", {"--injections 1", "--seed 3", "--jobs 2"}, 3, root.file("A"), shards,
                root.file("M"));
  const std::string a = root.file("A"), m = root.file("M");
  check_same_files(a, m, {"summary.txt", "injections.csv"});
  // injections.csv but its wall_s column (the 15th of 16).
  const std::string ia = file_bytes(a + "/injections.csv");
  CHECK(lines_of(ia).size() == 13);
  CHECK(without_column(ia, 14) == without_column(file_bytes(m + "/injections.csv"), 14));
  CHECK(ia != without_column(ia, 14));  // the control: the column is there to drop
  const auto host = [](const std::string& l, bool*) {
    return l.rfind("merged by loom_sim merge", 0) == 0 || l.rfind("flights=", 0) == 0;
  };
  const std::string sa = file_bytes(a + "/summary.txt"), sm = file_bytes(m + "/summary.txt");
  CHECK_MESSAGE(run_lines(sa, host) == run_lines(sm, host), first_difference(run_lines(sa, host), run_lines(sm, host)));
  CHECK(lines_of(sm).back().find("flights=12 ") == 0);
  CHECK(lines_of(sm).back().find("result=pass") != std::string::npos);
}

TEST_CASE("shard merge: a frontal evaluation as 4 shards merges into the evaluation but its time") {
  if (reduced_run("12 rendered clips replayed")) return;
  loom::test::TempFolder root;
  REQUIRE(root.ok());
  const std::vector<std::string> shards = {root.file("B1"), root.file("B2"), root.file("B3"), root.file("B4")};
  run_and_merge("frontal-eval", {"--seeds 2", "--seed 3", "--clips-per-kind 1", "--width 160", "--jobs 2", "--no-progress"},
                4, root.file("A"), shards, root.file("M"));
  const std::string a = root.file("A"), m = root.file("M");
  CHECK(loom::test::exists(a + "/seed_4/clips.csv"));
  check_same_files(a, m, {"frontal_eval.txt"});
  const auto host = [](const std::string& l, bool*) {
    return l.rfind("merged by loom_sim merge", 0) == 0 || l.rfind("frames ", 0) == 0;
  };
  const std::string ra = file_bytes(a + "/frontal_eval.txt"), rm = file_bytes(m + "/frontal_eval.txt");
  CHECK_MESSAGE(run_lines(ra, host) == run_lines(rm, host), first_difference(run_lines(ra, host), run_lines(rm, host)));
  CHECK(lines_of(ra).back().rfind("frontal_eval seeds=2", 0) == 0);
}
