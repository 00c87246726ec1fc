// hal/sim/recorded_camera: a recording folder replays in numeric order of N
// with its labels and times; everything wrong with the folder is refused at
// open with a message naming the file; a frame that goes bad later is one
// counted kError and the stream goes on.
#include <doctest/doctest.h>

#include <dirent.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "hal/sim/capacities.hpp"
#include "hal/sim/pgm_io.hpp"
#include "hal/sim/recorded_camera.hpp"
#include "tests/support/temp_folder.hpp"

using loom::MutableGreyImage;
using loom::hal::CameraFrame;
using loom::hal::CameraStatus;
using loom::hal::sim::RecordedCamera;
using loom::hal::sim::RecordedCameraConfig;
using loom::hal::sim::RecordingError;
using loom::test::pgm_bytes;
using loom::test::TempFolder;

namespace {

// A w x h frame whose every pixel is `value`, so a test can tell frames apart.
void write_frame(const TempFolder& folder, const std::string& name, int w, int h, std::uint8_t value) {
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(w) * h, value);
  REQUIRE(loom::hal::sim::write_pgm(folder.file(name).c_str(), loom::GreyImageView{pixels.data(), w, h, w}) ==
          loom::hal::sim::PgmError::kOk);
}

struct FrameBuffer {
  std::vector<std::uint8_t> bytes = std::vector<std::uint8_t>(loom::cap::kMaxImageBytes);
  MutableGreyImage image{bytes.data(), loom::cap::kMaxImageWidth_px, loom::cap::kMaxImageHeight_px,
                         loom::cap::kMaxImageWidth_px};
};

RecordedCameraConfig at_hz(double rate_hz) {
  RecordedCameraConfig config;
  config.frame_rate_hz = rate_hz;
  return config;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// frame_1.pgm .. frame_<count>.pgm, 4x4, all pixels 0.
void write_blank_frames(const TempFolder& folder, int count) {
  for (int n = 1; n <= count; ++n) write_frame(folder, "frame_" + std::to_string(n) + ".pgm", 4, 4, 0);
}

// Every frame the camera delivers until the stream ends (errors included as gaps).
std::vector<CameraFrame> replay(RecordedCamera* camera) {
  FrameBuffer buffer;
  std::vector<CameraFrame> frames;
  for (;;) {
    CameraFrame frame;
    const CameraStatus status = camera->next_frame(buffer.image, &frame);
    if (status == CameraStatus::kEndOfStream) break;
    if (status == CameraStatus::kOk) frames.push_back(frame);
  }
  return frames;
}

// Writes `side_file` with `contents` and opens the folder; a refusal must name the file.
RecordingError open_with(const TempFolder& folder, const char* side_file, const std::string& contents) {
  REQUIRE(folder.write(side_file, contents));
  RecordedCamera camera;
  const auto result = camera.open(folder.path().c_str(), RecordedCameraConfig{});
  if (!result.ok()) CHECK(contains(result.message, side_file));
  if (!result.ok()) CHECK(camera.frame_count() == 0);
  return result.error;
}

}  // namespace

TEST_CASE("recorded camera: frames replay in numeric order of N, gaps allowed, then end of stream") {
  TempFolder folder;
  REQUIRE(folder.ok());
  write_frame(folder, "frame_2.pgm", 6, 4, 20);
  write_frame(folder, "frame_10.pgm", 6, 4, 100);
  write_frame(folder, "frame_1.pgm", 6, 4, 10);
  RecordedCamera camera;
  const auto result = camera.open(folder.path().c_str(), at_hz(10.0));
  REQUIRE_MESSAGE(result.ok(), result.message);
  CHECK(camera.frame_count() == 3);
  CHECK(camera.width_px() == 6);
  CHECK(camera.height_px() == 4);
  CHECK_FALSE(camera.has_labels());
  CHECK_FALSE(camera.has_timestamps());
  const std::int64_t expected_ids[] = {1, 2, 10};
  FrameBuffer buffer;
  for (std::uint32_t i = 0; i < 3; ++i) {
    CHECK(camera.frame_id(i) == expected_ids[i]);
    CameraFrame frame;
    REQUIRE(camera.next_frame(buffer.image, &frame) == CameraStatus::kOk);
    CHECK(frame.source_id == expected_ids[i]);
    CHECK(frame.sequence == i);
    CHECK(frame.label == -1);
    CHECK(frame.image.width_px == 6);
    CHECK(frame.image.height_px == 4);
    CHECK(frame.image.at(5, 3) == expected_ids[i] * 10);
    CHECK(std::string(camera.last_error()).empty());
  }
  CameraFrame frame;
  CHECK(camera.next_frame(buffer.image, &frame) == CameraStatus::kEndOfStream);
  CHECK(camera.next_frame(buffer.image, &frame) == CameraStatus::kEndOfStream);
  CHECK(camera.dropped_frames() == 0);
}

TEST_CASE("recorded camera: without timestamps.txt frame_N is at (N - N_first) / frame_rate_hz: a gap in N is a gap in time") {
  TempFolder folder;
  REQUIRE(folder.ok());
  for (const char* name : {"frame_3.pgm", "frame_5.pgm", "frame_40.pgm", "frame_41.pgm"}) write_frame(folder, name, 4, 4, 1);
  RecordedCamera camera;
  REQUIRE(camera.open(folder.path().c_str(), at_hz(25.0)).ok());
  const std::vector<CameraFrame> frames = replay(&camera);
  REQUIRE(frames.size() == 4);
  const std::int64_t n[] = {3, 5, 40, 41};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    CHECK(frames[i].timestamp_us == std::llround(static_cast<double>(n[i] - 3) * 1e6 / 25.0));
    // N is the capture index: the firmware counts the frames missing between them.
    CHECK(frames[i].capture_index == n[i]);
    CHECK(frames[i].source_id == n[i]);
    CHECK(frames[i].sequence == i);
  }
  CHECK(frames[2].timestamp_us - frames[1].timestamp_us == 35 * 40000);  // 34 frames lost, 35 periods
  CHECK(frames[3].timestamp_us - frames[2].timestamp_us == 40000);
  CHECK(camera.dropped_frames() == 0);  // read errors only; lost captures are the firmware's count
}

TEST_CASE("recorded camera: with timestamps.txt the times are the file's, and N is still the capture index") {
  TempFolder folder;
  REQUIRE(folder.ok());
  for (const char* name : {"frame_1.pgm", "frame_2.pgm", "frame_12.pgm"}) write_frame(folder, name, 4, 4, 1);
  REQUIRE(folder.write("timestamps.txt", "0.5\n0.6\n0.65\n"));
  RecordedCamera camera;
  REQUIRE(camera.open(folder.path().c_str(), at_hz(10.0)).ok());
  const std::vector<CameraFrame> frames = replay(&camera);
  REQUIRE(frames.size() == 3);
  CHECK(frames[0].timestamp_us == 500000);
  CHECK(frames[1].timestamp_us == 600000);
  CHECK(frames[2].timestamp_us == 650000);
  CHECK(frames[2].capture_index == 12);
}

TEST_CASE("recorded camera: frame numbers that would span more than 1e9 s are refused") {
  TempFolder folder;
  REQUIRE(folder.ok());
  write_frame(folder, "frame_0.pgm", 4, 4, 1);
  write_frame(folder, "frame_999999999999999999.pgm", 4, 4, 1);
  RecordedCamera camera;
  const auto result = camera.open(folder.path().c_str(), at_hz(30.0));
  CHECK(result.error == RecordingError::kBadTimestamps);
}

TEST_CASE("recorded camera: leading zeros are part of the name, not of N") {
  TempFolder folder;
  REQUIRE(folder.ok());
  write_frame(folder, "frame_007.pgm", 4, 4, 7);
  write_frame(folder, "frame_08.pgm", 4, 4, 8);
  RecordedCamera camera;
  REQUIRE(camera.open(folder.path().c_str(), RecordedCameraConfig{}).ok());
  REQUIRE(camera.frame_count() == 2);
  FrameBuffer buffer;
  CameraFrame frame;
  REQUIRE(camera.next_frame(buffer.image, &frame) == CameraStatus::kOk);  // the file is found again
  CHECK(frame.source_id == 7);
  CHECK(frame.image.at(0, 0) == 7);
  REQUIRE(camera.next_frame(buffer.image, &frame) == CameraStatus::kOk);
  CHECK(frame.source_id == 8);
}

TEST_CASE("recorded camera: names that are not strictly frame_N.pgm are ignored and counted") {
  TempFolder folder;
  REQUIRE(folder.ok());
  write_frame(folder, "frame_1.pgm", 4, 4, 1);
  for (const char* name : {"frame_x.pgm", "frame_.pgm", "frame_-1.pgm", "frame_1.pgm.bak", "Frame_2.pgm",
                           "frame_3.PGM", "notes.csv"})
    write_frame(folder, name, 9, 9, 0);  // a different size: it would be refused if it were read
  RecordedCamera camera;
  const auto result = camera.open(folder.path().c_str(), RecordedCameraConfig{});
  REQUIRE_MESSAGE(result.ok(), result.message);
  CHECK(camera.frame_count() == 1);
  CHECK(camera.ignored_names() == 7);
}

TEST_CASE("recorded camera: labels.txt gives each frame its 0/1 in numeric order") {
  TempFolder folder;
  REQUIRE(folder.ok());
  write_frame(folder, "frame_10.pgm", 4, 4, 0);
  write_frame(folder, "frame_9.pgm", 4, 4, 0);
  write_frame(folder, "frame_11.pgm", 4, 4, 0);
  REQUIRE(folder.write("labels.txt", "1\n0 \r\n1\n\n"));
  RecordedCamera camera;
  REQUIRE(camera.open(folder.path().c_str(), RecordedCameraConfig{}).ok());
  CHECK(camera.has_labels());
  const std::vector<CameraFrame> frames = replay(&camera);
  REQUIRE(frames.size() == 3);
  CHECK(frames[0].label == 1);  // frame_9
  CHECK(frames[1].label == 0);  // frame_10
  CHECK(frames[2].label == 1);  // frame_11
}

TEST_CASE("recorded camera: a labels.txt with the wrong count or a token other than 0/1 is refused at open") {
  TempFolder folder;
  REQUIRE(folder.ok());
  write_blank_frames(folder, 2);
  CHECK(open_with(folder, "labels.txt", "0 1") == RecordingError::kOk);
  for (const char* labels : {"0", "0 1 1", "", "0 2", "0 x", "0 01", "1 -1", "0 1.0"}) {
    CAPTURE(labels);
    CHECK(open_with(folder, "labels.txt", labels) == RecordingError::kBadLabels);
  }
}

TEST_CASE("recorded camera: timestamps.txt gives each frame its time in seconds") {
  TempFolder folder;
  REQUIRE(folder.ok());
  write_blank_frames(folder, 3);
  REQUIRE(folder.write("timestamps.txt", "0.0\n0.5\n1.25e0\n"));
  RecordedCamera camera;
  REQUIRE(camera.open(folder.path().c_str(), at_hz(1000.0)).ok());  // the file wins over the rate
  CHECK(camera.has_timestamps());
  const std::vector<CameraFrame> frames = replay(&camera);
  REQUIRE(frames.size() == 3);
  CHECK(frames[0].timestamp_us == 0);
  CHECK(frames[1].timestamp_us == 500000);
  CHECK(frames[2].timestamp_us == 1250000);
}

TEST_CASE("recorded camera: timestamps that are not finite, not numbers, not increasing or miscounted are refused") {
  TempFolder folder;
  REQUIRE(folder.ok());
  write_blank_frames(folder, 2);
  CHECK(open_with(folder, "timestamps.txt", "-0.5 0.25") == RecordingError::kOk);
  for (const char* times : {"0.1 0.1", "0.2 0.1", "0 nan", "0 inf", "0 abc", "0 1s", "0", "0 1 2",
                            "0 0.0000001", "0 1e300"}) {
    CAPTURE(times);
    CHECK(open_with(folder, "timestamps.txt", times) == RecordingError::kBadTimestamps);
  }
}

TEST_CASE("recorded camera: frames of mixed sizes are refused, naming the first offender") {
  TempFolder folder;
  REQUIRE(folder.ok());
  write_frame(folder, "frame_1.pgm", 8, 6, 0);
  write_frame(folder, "frame_2.pgm", 8, 6, 0);
  write_frame(folder, "frame_3.pgm", 8, 5, 0);
  write_frame(folder, "frame_4.pgm", 7, 6, 0);
  RecordedCamera camera;
  const auto result = camera.open(folder.path().c_str(), RecordedCameraConfig{});
  CHECK(result.error == RecordingError::kMixedSizes);
  CHECK(contains(result.message, "frame_3.pgm"));
  CHECK(contains(result.message, "8x5"));
  CHECK(contains(result.message, "8x6"));
  CHECK_FALSE(camera.is_open());
}

TEST_CASE("recorded camera: frames larger than the frame buffer capacity are refused") {
  TempFolder folder;
  REQUIRE(folder.ok());
  write_frame(folder, "frame_1.pgm", loom::cap::kMaxImageWidth_px + 1, 2, 0);
  RecordedCamera camera;
  const auto result = camera.open(folder.path().c_str(), RecordedCameraConfig{});
  CHECK(result.error == RecordingError::kFrameTooLarge);
  CHECK(contains(result.message, "frame_1.pgm"));
}

TEST_CASE("recorded camera: an unreadable header, a duplicate N, an empty or missing folder are refused") {
  TempFolder folder;
  REQUIRE(folder.ok());
  RecordedCamera camera;
  SUBCASE("empty folder") {
    CHECK(camera.open(folder.path().c_str(), RecordedCameraConfig{}).error == RecordingError::kNoFrames);
  }
  SUBCASE("only other files") {
    REQUIRE(folder.write("labels.txt", "1"));
    REQUIRE(folder.write("readme.md", "x"));
    CHECK(camera.open(folder.path().c_str(), RecordedCameraConfig{}).error == RecordingError::kNoFrames);
  }
  SUBCASE("missing folder") {
    CHECK(camera.open((folder.path() + "/nope").c_str(), RecordedCameraConfig{}).error ==
          RecordingError::kCannotList);
  }
  SUBCASE("bad header") {
    write_frame(folder, "frame_1.pgm", 4, 4, 0);
    REQUIRE(folder.write("frame_2.pgm", "P2\n4 4\n255\n"));
    const auto result = camera.open(folder.path().c_str(), RecordedCameraConfig{});
    CHECK(result.error == RecordingError::kBadFrame);
    CHECK(contains(result.message, "frame_2.pgm"));
  }
  SUBCASE("duplicate number") {
    write_frame(folder, "frame_7.pgm", 4, 4, 0);
    write_frame(folder, "frame_007.pgm", 4, 4, 0);
    CHECK(camera.open(folder.path().c_str(), RecordedCameraConfig{}).error == RecordingError::kDuplicateFrame);
  }
  CHECK(camera.frame_count() == 0);
  FrameBuffer buffer;
  CameraFrame frame;
  CHECK(camera.next_frame(buffer.image, &frame) == CameraStatus::kEndOfStream);
}

TEST_CASE("recorded camera: a frame rate that is not finite and > 0 is a configuration error") {
  TempFolder folder;
  REQUIRE(folder.ok());
  write_frame(folder, "frame_1.pgm", 4, 4, 0);
  for (const double rate_hz : {0.0, -30.0, std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::infinity()}) {
    CAPTURE(rate_hz);
    RecordedCamera camera;
    CHECK(camera.open(folder.path().c_str(), at_hz(rate_hz)).error == RecordingError::kBadConfig);
  }
  RecordedCamera camera;
  CHECK(camera.open(nullptr, RecordedCameraConfig{}).error == RecordingError::kBadConfig);
}

TEST_CASE("recorded camera: a frame truncated after open is one counted kError, then the next frame comes") {
  TempFolder folder;
  REQUIRE(folder.ok());
  write_frame(folder, "frame_1.pgm", 8, 8, 1);
  write_frame(folder, "frame_2.pgm", 8, 8, 2);
  write_frame(folder, "frame_3.pgm", 8, 8, 3);
  write_frame(folder, "frame_4.pgm", 8, 8, 4);
  RecordedCamera camera;
  REQUIRE(camera.open(folder.path().c_str(), RecordedCameraConfig{}).ok());
  REQUIRE(::truncate(folder.file("frame_2.pgm").c_str(), 20) == 0);  // header + a few pixels
  REQUIRE(::unlink(folder.file("frame_3.pgm").c_str()) == 0);
  FrameBuffer buffer;
  CameraFrame frame;
  REQUIRE(camera.next_frame(buffer.image, &frame) == CameraStatus::kOk);
  CHECK(frame.source_id == 1);

  CHECK(camera.next_frame(buffer.image, &frame) == CameraStatus::kError);
  const std::string truncated_error = camera.last_error();
  CHECK(contains(truncated_error, "frame_2.pgm"));
  CHECK(contains(truncated_error, "truncated"));
  CHECK(camera.dropped_frames() == 1);

  CHECK(camera.next_frame(buffer.image, &frame) == CameraStatus::kError);
  CHECK(contains(camera.last_error(), "frame_3.pgm"));
  CHECK(camera.dropped_frames() == 2);

  REQUIRE(camera.next_frame(buffer.image, &frame) == CameraStatus::kOk);
  CHECK(frame.source_id == 4);
  CHECK(frame.sequence == 1);                                       // counts delivered frames
  CHECK(frame.timestamp_us == std::llround(3 * 1e6 / RecordedCameraConfig{}.frame_rate_hz));  // keeps its slot
  CHECK(frame.image.at(7, 7) == 4);
  CHECK(std::string(camera.last_error()).empty());
  CHECK(camera.next_frame(buffer.image, &frame) == CameraStatus::kEndOfStream);
}

TEST_CASE("recorded camera: a destination smaller than the frame is a counted kError, not a crop") {
  TempFolder folder;
  REQUIRE(folder.ok());
  write_frame(folder, "frame_1.pgm", 8, 8, 1);
  write_frame(folder, "frame_2.pgm", 8, 8, 2);
  RecordedCamera camera;
  REQUIRE(camera.open(folder.path().c_str(), RecordedCameraConfig{}).ok());
  std::vector<std::uint8_t> small(4 * 4);
  CameraFrame frame;
  CHECK(camera.next_frame(MutableGreyImage{small.data(), 4, 4, 4}, &frame) == CameraStatus::kError);
  CHECK(contains(camera.last_error(), "frame_1.pgm"));
  CHECK(camera.dropped_frames() == 1);
  FrameBuffer buffer;
  CHECK(camera.next_frame(buffer.image, &frame) == CameraStatus::kOk);
  CHECK(frame.source_id == 2);
}

TEST_CASE("recorded camera: opening again starts a new replay with fresh counters") {
  TempFolder folder;
  REQUIRE(folder.ok());
  write_frame(folder, "frame_1.pgm", 4, 4, 1);
  write_frame(folder, "frame_2.pgm", 4, 4, 2);
  RecordedCamera camera;
  REQUIRE(camera.open(folder.path().c_str(), RecordedCameraConfig{}).ok());
  FrameBuffer buffer;
  CameraFrame frame;
  std::vector<std::uint8_t> small(1);
  CHECK(camera.next_frame(MutableGreyImage{small.data(), 1, 1, 1}, &frame) == CameraStatus::kError);
  CHECK(camera.dropped_frames() == 1);
  REQUIRE(camera.open(folder.path().c_str(), RecordedCameraConfig{}).ok());
  CHECK(camera.dropped_frames() == 0);
  CHECK(camera.position() == 0);
  REQUIRE(camera.next_frame(buffer.image, &frame) == CameraStatus::kOk);
  CHECK(frame.source_id == 1);
  CHECK(frame.sequence == 0);
}

TEST_CASE("recorded camera: every development sequence opens and replays without a dropped frame") {
  const std::string data_dir = LOOM_DATA_DIR;
  const char* sequences[] = {"himax/test_2", "zurich/GOPR0200", "moving/vtest_a"};
  for (const char* sequence : sequences) {
    const std::string dir = data_dir + "/" + sequence;
    if (::access(dir.c_str(), R_OK) != 0) {
      MESSAGE("skipped: no data at " << dir);
      continue;
    }
    CAPTURE(sequence);
    // Count the frames independently of the camera.
    std::size_t files = 0;
    if (DIR* listing = ::opendir(dir.c_str())) {
      for (const dirent* e = ::readdir(listing); e != nullptr; e = ::readdir(listing))
        if (std::string(e->d_name).rfind("frame_", 0) == 0) ++files;
      ::closedir(listing);
    }
    RecordedCamera camera;
    const auto result = camera.open(dir.c_str(), RecordedCameraConfig{});
    REQUIRE_MESSAGE(result.ok(), result.message);
    CHECK(camera.frame_count() == files);
    CHECK(camera.has_labels() == (::access((dir + "/labels.txt").c_str(), R_OK) == 0));
    const std::vector<CameraFrame> frames = replay(&camera);
    CHECK(frames.size() == files);
    CHECK(camera.dropped_frames() == 0);
    for (std::size_t i = 1; i < frames.size(); ++i) {
      REQUIRE(frames[i].source_id > frames[i - 1].source_id);
      REQUIRE(frames[i].timestamp_us > frames[i - 1].timestamp_us);
    }
  }
}

TEST_CASE("recorded camera: every open error has a readable name") {
  for (int e = 0; e <= static_cast<int>(RecordingError::kBadTimestamps); ++e)
    CHECK(std::string(loom::hal::sim::to_string(static_cast<RecordingError>(e))) != "?");
}
