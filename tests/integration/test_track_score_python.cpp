// The C++ lenient track score (host_sim/scoring/track_score) equals
// ../shared/tools/score_tracks.py on the same files: a hand-made case, the
// vtest_a pseudo truth with perturbed tracks, and a rendered intruder
// sequence. Skipped, saying so, without python3 or the tools folder.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "host_sim/render/intruder_scene.hpp"
#include "host_sim/render/texture.hpp"
#include "host_sim/scoring/track_score.hpp"
#include "tests/support/temp_folder.hpp"

namespace {

using namespace loom::host;

bool python_available() { return std::system("python3 -c 'pass' >/dev/null 2>&1") == 0; }

bool tools_available() {
  const std::string script = std::string(LOOM_TOOLS_DIR) + "/score_tracks.py";
  std::FILE* file = std::fopen(script.c_str(), "r");
  if (file != nullptr) std::fclose(file);
  return file != nullptr;
}

struct PythonScore {
  int truth_boxes = -1;
  int track_boxes = -1;
  double recall = -1.0;
  double precision = -1.0;
};

PythonScore run_python(const std::string& truth, const std::string& tracks) {
  const std::string command =
      "python3 '" + std::string(LOOM_TOOLS_DIR) + "/score_tracks.py' '" + truth + "' '" + tracks + "'";
  PythonScore score;
  std::FILE* pipe = ::popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char line[256] = {};
  const bool got = std::fgets(line, sizeof line, pipe) != nullptr;
  ::pclose(pipe);
  REQUIRE(got);
  REQUIRE(std::sscanf(line, "truth_boxes=%d track_boxes=%d recall=%lf precision=%lf", &score.truth_boxes,
                      &score.track_boxes, &score.recall, &score.precision) == 4);
  return score;
}

void check_same_as_python(const std::string& truth, const std::string& tracks) {
  TrackScore cpp;
  std::string error;
  REQUIRE_MESSAGE(score_tracks_files(truth, tracks, TrackScoreConfig{}, &cpp, &error), error);
  const PythonScore py = run_python(truth, tracks);
  CHECK(cpp.truth_boxes == py.truth_boxes);
  CHECK(cpp.track_boxes == py.track_boxes);
  // The script prints 3 decimals.
  CHECK(std::abs(cpp.lenient_recall - py.recall) <= 0.0005 + 1e-12);
  CHECK(std::abs(cpp.lenient_precision - py.precision) <= 0.0005 + 1e-12);
}

// Tracks made from truth rows: some exact, some shifted (a few off by more
// than a box), some shrunk about their centre (centre inside, low IoU),
// some dropped, tentative and deleted copies, and false boxes, also in
// frames before the first truth frame.
std::string perturbed_tracks(const std::vector<ScoredBox>& truth, std::uint64_t seed) {
  SeededRandom rng(seed);
  std::string csv = "frame,track_id,x,y,w,h,vx,vy,state\n";
  char row[160];
  int next_id = 1;
  const auto add = [&](int frame, double x, double y, double w, double h, const char* state) {
    std::snprintf(row, sizeof row, "%d,%d,%.3f,%.3f,%.3f,%.3f,0,0,%s\n", frame, next_id++, x, y, w, h, state);
    csv += row;
  };
  for (int f = 1; f < 10; ++f) add(f, 10.0 * f, 20.0, 15.0, 15.0, "confirmed");
  for (const ScoredBox& t : truth) {
    const double kind = rng.uniform01();
    if (kind < 0.15) continue;
    if (kind < 0.45) {
      add(t.frame, t.x_px, t.y_px, t.w_px, t.h_px, "confirmed");
    } else if (kind < 0.7) {
      const double dx = rng.uniform(-1.2, 1.2) * t.w_px;
      add(t.frame, t.x_px + dx, t.y_px + rng.uniform(-0.5, 0.5) * t.h_px, t.w_px, t.h_px, "confirmed");
    } else if (kind < 0.85) {
      add(t.frame, t.x_px + 0.4 * t.w_px, t.y_px + 0.4 * t.h_px, 0.2 * t.w_px, 0.2 * t.h_px, "coasting");
    } else {
      add(t.frame, t.x_px, t.y_px, t.w_px, t.h_px, rng.uniform01() < 0.5 ? "tentative" : "deleted");
    }
    if (rng.uniform01() < 0.1) add(t.frame, rng.uniform(0, 300), rng.uniform(0, 220), 12, 12, "confirmed");
  }
  return csv;
}

}  // namespace

TEST_CASE("the C++ lenient track score equals score_tracks.py") {
  if (!python_available() || !tools_available()) {
    MESSAGE("python3 or " LOOM_TOOLS_DIR "/score_tracks.py absent: comparison skipped");
    return;
  }
  loom::test::TempFolder folder;
  REQUIRE(folder.ok());

  SUBCASE("a hand-made case") {
    REQUIRE(folder.write("truth.csv", "frame,x,y,w,h\n2,0,0,10,10\n2,50,50,10,10\n3,0,0,10,10\n"));
    REQUIRE(folder.write("tracks.csv",
                         "frame,track_id,x,y,w,h,state\n1,1,0,0,10,10,confirmed\n2,1,1,1,10,10,confirmed\n"
                         "2,2,8,8,20,20,confirmed\n2,3,50,50,10,10,Tentative\n3,1,2,2,14,14,confirmed\n"
                         "4,1,0,0,10,10,confirmed\n"));
    check_same_as_python(folder.file("truth.csv"), folder.file("tracks.csv"));
  }

  SUBCASE("the vtest_a pseudo truth with perturbed tracks") {
    const std::string truth = std::string(LOOM_DATA_DIR) + "/moving/vtest_a/truth.csv";
    std::vector<ScoredBox> boxes;
    bool has_ids = false;
    std::string error;
    if (!read_truth_csv(truth, &boxes, &has_ids, &error)) {
      MESSAGE("no " << truth << ": skipped");
      return;
    }
    REQUIRE(boxes.size() > 100);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      REQUIRE(folder.write("tracks.csv", perturbed_tracks(boxes, seed)));
      check_same_as_python(truth, folder.file("tracks.csv"));
    }
  }

  SUBCASE("a rendered intruder sequence with perturbed tracks") {
    IntruderSetSpec spec;
    spec.frames = 40;
    IntruderSequence sequence;
    std::string error;
    REQUIRE(make_intruder_sequence(spec, 2, &sequence, &error));
    const std::string dir = folder.file("seq_02");
    REQUIRE_MESSAGE(render_intruder_recording(sequence, dir, &error), error);
    std::vector<ScoredBox> boxes;
    bool has_ids = false;
    REQUIRE(read_truth_csv(dir + "/truth.csv", &boxes, &has_ids, &error));
    REQUIRE(has_ids);
    REQUIRE(folder.write("tracks.csv", perturbed_tracks(boxes, 7)));
    check_same_as_python(dir + "/truth.csv", folder.file("tracks.csv"));
  }
}
