// What a shard hands the merge besides its CSVs (docs/closed-loop.md,
// "Sharding and merging"): the campaign's and the encounters' totals, the
// fault campaigns' and the frontal evaluation's per-item records. Each is
// read back to exactly what was written, totals add up as the whole run's
// would, and a damaged or incomplete file is refused with the reason.
#include <doctest/doctest.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/span.hpp"
#include "firmware/board_profiles.hpp"
#include "host_sim/app/campaign_report.hpp"
#include "host_sim/app/encounter_report.hpp"
#include "host_sim/app/fault_records.hpp"
#include "host_sim/app/frontal_records.hpp"
#include "tests/support/folder_files.hpp"
#include "tests/support/temp_folder.hpp"

namespace {

using loom::test::TempFolder;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

loom::host::CampaignTotals campaign_totals(int scale) {
  loom::host::CampaignTotals z;
  z.tally[0][1][0] = {3 * scale, 2 * scale};
  z.tally[1][5][1] = {scale, scale};
  z.bare[1] = {2, 1};
  z.flights_ok = 4 * scale;
  z.successes = 3 * scale;
  z.straight_ok = 3 * scale;
  z.hover_ok = scale;
  z.frames = 1000 * scale;
  z.false_alarm_frames = 7;
  z.errors = scale - 1;
  z.not_encountered = 1;
  z.distances = {2.1234567890123, 0.1 * scale, 1.0 / 3.0};
  const loom::fw::BoardProfile& board = loom::fw::board_profile(loom::fw::BoardId::kWorkstation);
  for (const loom::fw::TaskRow& row : loom::Span<const loom::fw::TaskRow>(board.rows, board.row_count)) {
    loom::host::FlightResult::TaskTimes t;
    t.name = row.name;
    t.budget_us = row.budget_us;
    t.stats.runs = 100u * unsigned(scale);
    t.stats.total_time_us = 12345 * scale;
    t.stats.max_time_us = 400 + scale;
    t.stats.overruns = unsigned(scale);
    z.tasks.push_back(t);
  }
  z.render_s = 0.7 * scale;
  z.app_s = 1.9 * scale;
  z.plotted[0] = {scale == 1 ? 0 : 4, "indoor_flight"};
  return z;
}

}  // namespace

TEST_CASE("shard records: the campaign's totals are read back exactly and add up") {
  TempFolder dir;
  REQUIRE(dir.ok());
  const loom::host::CampaignTotals a = campaign_totals(1);
  std::string error;
  REQUIRE_MESSAGE(loom::host::write_campaign_totals(dir.file("t.txt"), a, &error), error);
  loom::host::CampaignTotals b;
  REQUIRE_MESSAGE(loom::host::read_campaign_totals(dir.file("t.txt"), &b, &error), error);
  CHECK(b.tally[0][1][0].situated == 3);
  CHECK(b.tally[1][5][1].detected == 1);
  CHECK(b.bare[1].situated == 2);
  CHECK(b.frames == 1000);
  CHECK(b.errors == 0);
  REQUIRE(b.distances.size() == a.distances.size());
  for (std::size_t i = 0; i < a.distances.size(); ++i) CHECK(same_bits(a.distances[i], b.distances[i]));
  REQUIRE(b.tasks.size() == a.tasks.size());
  CHECK(b.tasks[1].name == a.tasks[1].name);  // the firmware's own string
  CHECK(b.tasks[1].stats.total_time_us == 12345);
  CHECK(same_bits(b.app_s, a.app_s));
  CHECK(b.plotted[0].flight == 0);
  CHECK(b.plotted[0].name == "indoor_flight");
  CHECK(b.plotted[1].flight == -1);
  // Two shards' totals: counts and times summed, the distances pooled, the lower plotted flight kept.
  loom::host::add_totals(campaign_totals(2), &b);
  CHECK(b.tally[0][1][0].situated == 9);
  CHECK(b.flights_ok == 12);
  CHECK(b.errors == 1);
  CHECK(b.distances.size() == 6);
  CHECK(b.tasks[0].stats.runs == 300);
  CHECK(b.tasks[0].stats.max_time_us == 402);
  CHECK(b.plotted[0].flight == 0);
}

TEST_CASE("shard records: damaged campaign totals are refused, naming the file") {
  TempFolder dir;
  REQUIRE(dir.ok());
  std::string error;
  REQUIRE(loom::host::write_campaign_totals(dir.file("t.txt"), campaign_totals(1), &error));
  const std::string good = loom::test::file_bytes(dir.file("t.txt"));
  loom::host::CampaignTotals z;
  const auto refused = [&](const std::string& bytes, const char* expected) {
    REQUIRE(dir.write("bad.txt", bytes));
    CHECK_FALSE(loom::host::read_campaign_totals(dir.file("bad.txt"), &z, &error));
    CHECK_MESSAGE(error.find(expected) != std::string::npos, error);
    CHECK(error.find(dir.file("bad.txt")) != std::string::npos);
  };
  refused(good.substr(0, good.size() - 1), "truncated");
  refused(good.substr(0, good.find("\ntask ")) + "\n", "no 'render_s' line");
  refused("loom_sim_campaign_totals 2\n", "format 2");
  refused("loom_sim_encounter_totals 1\n", "no 'loom_sim_campaign_totals' line");
  std::string bad_task = good;
  bad_task.replace(bad_task.find("task capture"), 12, "task cupture");
  refused(bad_task, "not a firmware task's times");
  std::string negative = good;
  negative.insert(negative.find(' ', negative.find("counts ") + 7) + 1, "-");  // the first count below 0
  refused(negative, "is not a count");
}

TEST_CASE("shard records: the encounters' totals are read back exactly and add up") {
  loom::host::EncounterTotals a;
  a.flown[0][3] = 2;
  a.ok[loom::host::kEncounterAllRow][3] = 1;
  a.separation[3] = {0.25, 1.0 / 7.0};
  a.overhead[1] = {0.031};
  a.plans[3] = 17;
  a.plan_ms = {0.01, 0.75};
  a.overruns = 1;
  a.plan_runs = 2;
  a.max_nodes = 51;
  a.node_capacity = 256;
  a.first_encounter = 3;
  a.safety_radius_m = 0.95;
  TempFolder dir;
  REQUIRE(dir.ok());
  std::string error;
  REQUIRE(loom::host::write_encounter_totals(dir.file("t.txt"), a, &error));
  loom::host::EncounterTotals b;
  REQUIRE_MESSAGE(loom::host::read_encounter_totals(dir.file("t.txt"), &b, &error), error);
  CHECK(b.flown[0][3] == 2);
  CHECK(b.separation[3].size() == 2);
  CHECK(same_bits(b.separation[3][1], 1.0 / 7.0));
  CHECK(b.plans[3] == 17);
  CHECK(b.node_capacity == 256);
  CHECK(b.first_encounter == 3);
  loom::host::EncounterTotals c;
  c.first_encounter = 0;
  c.safety_radius_m = 0.9;
  c.flown[0][3] = 1;
  c.max_nodes = 60;
  loom::host::add_totals(c, &b);
  CHECK(b.flown[0][3] == 3);
  CHECK(b.max_nodes == 60);
  CHECK(b.first_encounter == 0);  // the radius of the set's first encounter
  CHECK(b.safety_radius_m == 0.9);
}

TEST_CASE("shard records: fault and stacked records round trip; a lost or damaged row is refused") {
  std::vector<loom::host::FaultFlightRecord> faults(3);
  for (int i = 0; i < 3; ++i) {
    loom::host::FaultFlightRecord& r = faults[std::size_t(i)];
    r.flight = i;
    r.injection.kind = static_cast<loom::host::InjectedFault>(i + 4);
    r.injection.onset_s = 1.0 + i / 3.0;
    r.injection.duration_s = 0.1 * (i + 1);
    r.flew = i != 1;
    r.reached = i == 0;
    r.time_to_safe_s = i == 2 ? -1.0 : 0.137;
    r.handover_due = i - 1;
    r.other_faults = 0x80000001u;
    r.wall_s = 0.6;
  }
  faults[1].error = "could not fly: out of room, pool 3\nsecond line";
  faults[2].control = true;
  const std::string csv = loom::host::fault_records_csv(faults);
  std::vector<loom::host::FaultFlightRecord> back;
  std::string error;
  REQUIRE_MESSAGE(loom::host::read_fault_records(csv, 3, &back, &error), error);
  REQUIRE(back.size() == 3);
  for (int i = 0; i < 3; ++i) {
    CHECK(back[std::size_t(i)].flight == i);
    CHECK(back[std::size_t(i)].injection.kind == faults[std::size_t(i)].injection.kind);
    CHECK(same_bits(back[std::size_t(i)].injection.onset_s, faults[std::size_t(i)].injection.onset_s));
    CHECK(back[std::size_t(i)].handover_due == faults[std::size_t(i)].handover_due);
    CHECK(back[std::size_t(i)].other_faults == 0x80000001u);
  }
  CHECK(back[1].error == "could not fly: out of room, pool 3 second line");  // one line, its commas kept
  CHECK(back[2].control);
  CHECK_FALSE(back[1].flew);
  // A row lost, a row damaged, one item too few.
  std::string lost = csv;
  lost.erase(lost.find("\n1,") + 1, lost.find("\n2,") - lost.find("\n1,"));
  CHECK_FALSE(loom::host::read_fault_records(lost, 3, &back, &error));
  CHECK(error.find("no item 1") != std::string::npos);
  std::string damaged = csv;
  damaged.replace(damaged.find("\n2,") + 3, 1, "x");
  CHECK_FALSE(loom::host::read_fault_records(damaged, 3, &back, &error));
  CHECK(error.find("item 2: not a record") != std::string::npos);
  CHECK_FALSE(loom::host::read_fault_records(csv, 4, &back, &error));
  CHECK(error.find("end at item 3 of 4") != std::string::npos);

  std::vector<loom::host::StackedFlightRecord> stacked(2);
  stacked[0].seed = 7;
  stacked[0].index = 0;
  stacked[0].group = 3;
  stacked[0].injections = {{loom::host::InjectedFault::kLinkLoss, 2.5, 1.25}, {loom::host::InjectedFault::kNanState, 2.75, 0.5}};
  stacked[0].flew = true;
  stacked[0].verdict.faults.resize(2);
  stacked[0].verdict.faults[1].judged_runs = 1;
  stacked[0].verdict.faults[1].worst_time_s = 0.196;
  stacked[0].verdict.failed = loom::host::kRuleEnd;
  stacked[0].raised = 0x41;
  stacked[1].seed = 7;
  stacked[1].index = 1;
  stacked[1].group = -1;
  stacked[1].flew = true;
  REQUIRE_MESSAGE(loom::host::read_stacked_records(loom::host::stacked_records_csv(stacked, 7, 2), 2, &stacked, &error),
                  error);
  REQUIRE(stacked[0].injections.size() == 2);
  CHECK(stacked[0].injections[1].kind == loom::host::InjectedFault::kNanState);
  CHECK(stacked[0].injections[0].duration_s == 1.25);
  CHECK(stacked[0].verdict.faults.size() == 2);
  CHECK(stacked[0].verdict.faults[1].worst_time_s == 0.196);
  CHECK(stacked[0].verdict.failed == loom::host::kRuleEnd);
  CHECK(stacked[0].raised == 0x41);
  CHECK(stacked[1].control());
  CHECK(stacked[1].injections.empty());
}

TEST_CASE("shard records: frontal clip records round trip into the run's result") {
  loom::host::FrontalEvalOptions o;
  o.seeds = 2;
  o.first_seed = 4;
  o.clips_per_kind = 2;
  std::vector<loom::host::FrontalClipRecord> records;
  for (int j = 0; j < 12; ++j) {
    loom::host::FrontalClipRecord r;
    r.job = j;
    r.seed_slot = j / 6;
    r.frames = 100 + j;
    r.score.kind = static_cast<loom::host::FrontalClipKind>((j / 2) % 3);
    r.score.frames = 90 + j;
    r.score.first_flag_frame = j % 2 == 0 ? 40 : -1;
    r.score.first_flag_ttc_s = j % 2 == 0 ? 1.0 / (j + 1) : -1.0;
    r.score.outcome = r.score.kind == loom::host::FrontalClipKind::kApproach
                          ? (j % 2 == 0 ? loom::host::ApproachOutcome::kInWindow : loom::host::ApproachOutcome::kNeverFlagged)
                          : loom::host::ApproachOutcome::kNone;
    records.push_back(r);
  }
  CHECK(loom::host::frontal_job_index(o, 1, loom::host::FrontalClipKind::kPassing, 1) == 9);
  std::vector<loom::host::FrontalClipRecord> back;
  std::string error;
  REQUIRE_MESSAGE(loom::host::read_frontal_records(loom::host::frontal_records_csv(records), 12, &back, &error), error);
  REQUIRE(back.size() == 12);
  CHECK(same_bits(back[4].score.first_flag_ttc_s, 1.0 / 5.0));
  CHECK(back[11].seed_slot == 1);
  loom::host::FrontalEvalResult from_records, from_back;
  loom::host::frontal_result_of(o, records, &from_records);
  loom::host::frontal_result_of(o, back, &from_back);
  CHECK(from_back.frames == from_records.frames);
  CHECK(from_back.frames == 12 * 100 + 66);
  CHECK(from_back.seeds == std::vector<int>{4, 5});
  CHECK(from_back.per_seed[0].approaches == 2);
  CHECK(from_back.per_seed[0].in_window == 1);
  CHECK(loom::host::frontal_eval_line(from_back.summary) == loom::host::frontal_eval_line(from_records.summary));
}
