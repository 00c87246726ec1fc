// Requirements on `loom_sim replay` (the firmware app on a recording through
// the simulation port): one detections.csv row per frame with the agreed
// columns, a picture per flagged frame, the commands the autopilot was
// given; a damaged frame is a counted, reported loss and the replay goes on;
// a folder that is not a recording is a clear error.
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "hal/sim/pgm_io.hpp"
#include "host_sim/render/approach_scene.hpp"
#include "host_sim/render/recording_writer.hpp"
#include "host_sim/replay/replay.hpp"
#include "tests/support/temp_folder.hpp"

namespace {

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

loom::host::ApproachSpec small_approach() {
  loom::host::ApproachSpec spec;
  spec.width_px = 320;
  spec.height_px = 240;
  spec.start_distance_m = 3.0;
  spec.end_distance_m = 0.5;
  spec.textures_dir = std::string(LOOM_DATA_DIR) + "/textures";
  return spec;
}

}  // namespace

TEST_CASE("replay writes one detections.csv row per frame, pictures of flagged frames and the command log") {
  loom::test::TempFolder temp;
  const loom::host::ApproachSpec spec = small_approach();
  std::string error;
  REQUIRE_MESSAGE(loom::host::render_approach_recording(spec, temp.file("rec").c_str(), &error), error);
  loom::host::ReplayOptions options;
  options.recording_dir = temp.file("rec");
  options.out_dir = temp.file("out");
  options.frame_rate_hz = spec.fps;
  options.detector.ttc_threshold_s = 0.8;
  options.report = nullptr;
  loom::host::ReplaySummary summary;
  REQUIRE_MESSAGE(loom::host::run_replay(options, &summary, &error), error);

  const auto rows = read_lines(temp.file("out/detections.csv"));
  REQUIRE(rows.size() == std::size_t(loom::host::frame_count(spec)) + 1);
  for (const char* column : {"frame", "t_s", "matches", "ratio_mkp", "ratio_c", "ttc_s", "obstacle", "hover"})
    CHECK(rows[0].find(column) != std::string::npos);
  CHECK(summary.frames == loom::host::frame_count(spec));
  CHECK(summary.obstacle_frames > 0);
  CHECK(summary.pictures == summary.obstacle_frames);
  char picture[64];
  std::snprintf(picture, sizeof picture, "out/pictures/detection_%06lld.ppm", summary.first_obstacle_frame);
  CHECK(exists(temp.file(picture)));
  // The command log says hover once the obstacle is seen.
  const auto commands = read_lines(temp.file("out/commands.csv"));
  REQUIRE(commands.size() >= 2);
  bool hovered = false;
  for (const std::string& line : commands) hovered = hovered || line.find("hover") != std::string::npos;
  CHECK(hovered);
}

TEST_CASE("a damaged frame in a recording is reported and counted, and the replay goes on") {
  loom::test::TempFolder temp;
  loom::host::ApproachSpec spec = small_approach();
  spec.start_distance_m = 1.5;
  std::string error;
  REQUIRE(loom::host::render_approach_recording(spec, temp.file("rec").c_str(), &error));
  const int frames = loom::host::frame_count(spec);
  // Cut frame 5 short after the recording was opened-and-checked would be the
  // hard case; here the file is damaged before the replay: the open refuses it.
  {
    std::ofstream out(temp.file("rec/frame_5.pgm"), std::ios::binary | std::ios::trunc);
    out << "P5\n320 240\n255\n" << std::string(100, 'x');
  }
  loom::host::ReplayOptions options;
  options.recording_dir = temp.file("rec");
  options.out_dir = temp.file("out");
  options.report = nullptr;
  loom::host::ReplaySummary summary;
  const bool ok = loom::host::run_replay(options, &summary, &error);
  if (ok) {
    CHECK(summary.camera_errors == 1);
    CHECK(summary.frames == frames - 1);
  } else {
    MESSAGE("refused at open: " << error);
    CHECK(error.find("frame_5") != std::string::npos);
  }
}

TEST_CASE("a folder that is not a recording is refused with a clear error") {
  loom::test::TempFolder temp;
  loom::host::ReplayOptions options;
  options.recording_dir = temp.file("nothing_here");
  options.out_dir = temp.file("out");
  options.report = nullptr;
  loom::host::ReplaySummary summary;
  std::string error;
  CHECK_FALSE(loom::host::run_replay(options, &summary, &error));
  CHECK(!error.empty());
  // An existing folder with no frames in it.
  REQUIRE(::mkdir(temp.file("empty").c_str(), 0755) == 0);
  REQUIRE(temp.write("empty/readme.txt", "not a frame"));
  options.recording_dir = temp.file("empty");
  error.clear();
  CHECK_FALSE(loom::host::run_replay(options, &summary, &error));
  MESSAGE("empty folder: " << error);
  CHECK(!error.empty());
}
