// `loom_sim state-eval` end to end on a small set (one seed, four
// sequences, procedural textures): the intruder scenes rendered, the truth
// boxes tracked, the vehicle's state through the sensor-error model, the
// states scored. The figures' values are the estimator's; what is checked
// is what makes them trustworthy: every state has a range spread, the
// range is not claimed observable in scenes that give no parallax (a slow,
// non-manoeuvring camera: docs/obstacle-state.md, "Measured error against
// rendered truth"), and the NEES per track is of a consistent filter's
// order (3 for 3 dof), not of an over-confident one's (thousands before).
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <doctest/doctest.h>

#include "host_sim/app/cli_args.hpp"
#include "host_sim/app/state_eval_command.hpp"
#include "tests/support/emulation.hpp"
#include "tests/support/temp_folder.hpp"

using namespace loom::host;

TEST_CASE("state-eval: one seed through the sensor-error model gives consistent, honest states") {
  if (loom::test::under_emulation()) {
    MESSAGE("skipped under qemu: rendering the sequences takes minutes emulated");
    return;
  }
  loom::test::TempFolder tmp;
  REQUIRE(tmp.ok());
  const std::string out = tmp.file("eval");
  std::vector<std::string> words = {"state-eval", "--seeds", "1",  "--seed", "9001", "--sequences", "4",
                                    "--out",      out,       "--data", tmp.file("no-data")};
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  const CliArgs args(static_cast<int>(argv.size()), argv.data(), 1);
  REQUIRE(run_state_eval_command(args, "") == 0);
  std::ifstream csv(out + "/state_errors.csv");
  REQUIRE(csv.good());
  std::string line;
  REQUIRE(std::getline(csv, line));
  std::vector<std::string> header;
  {
    std::stringstream h(line);
    for (std::string cell; std::getline(h, cell, ',');) header.push_back(cell);
  }
  auto column = [&](const char* name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    FAIL("no column ", name);
    return std::size_t{0};
  };
  const std::size_t c_seq = column("sequence"), c_track = column("track_id"), c_age = column("age_s"),
                    c_nees = column("nees_position"), c_obs = column("range_observable"),
                    c_rel = column("range_rel_std");
  std::map<std::pair<int, int>, std::vector<double>> nees;
  int rows = 0, observable = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::stringstream r(line);
    for (std::string cell; std::getline(r, cell, ',');) cells.push_back(cell);
    REQUIRE(cells.size() == header.size());
    ++rows;
    CHECK(std::stod(cells[c_rel]) > 0.0);
    observable += std::stoi(cells[c_obs]);
    if (std::stod(cells[c_age]) >= 1.0 && std::isfinite(std::stod(cells[c_nees])))
      nees[{std::stoi(cells[c_seq]), std::stoi(cells[c_track])}].push_back(std::stod(cells[c_nees]));
  }
  REQUIRE(rows > 200);
  CHECK(observable < rows / 20);  // no parallax here: the range is the size prior's
  REQUIRE(nees.size() >= 5);
  double mean = 0.0;
  for (const auto& t : nees) {
    double sum = 0.0;
    for (double x : t.second) sum += x;
    mean += sum / static_cast<double>(t.second.size()) / static_cast<double>(nees.size());
  }
  CHECK(mean > 1.0);   // not uselessly wide
  CHECK(mean < 10.0);  // not over-confident
  std::ifstream text(out + "/state_eval.txt");
  std::stringstream all;
  all << text.rdbuf();
  CHECK(all.str().find("NEES_pos inside its band on") != std::string::npos);
  CHECK(all.str().find("leave-one-seed-out") != std::string::npos);
}
