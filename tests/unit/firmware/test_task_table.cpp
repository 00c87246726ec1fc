// The timetable adds up (firmware/task_table.hpp, firmware/board_profiles.hpp;
// docs/timing-budget.md, "Board profiles"): a table whose due budgets on
// some frame exceed the camera period less the margin is refused, naming
// the frame; every shipped board's table fits; tasks at half the camera
// rate with phases 0 and 1 take turns, in the scheduler and in the app.
#include <doctest/doctest.h>

#include <cstring>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "firmware/board_profiles.hpp"
#include "firmware/detection_app.hpp"
#include "firmware/scheduler.hpp"
#include "hal/sim/recording_autopilot.hpp"

using loom::fw::TaskId;
using loom::fw::TaskRow;
using loom::fw::TimetableError;

namespace {

// The Pi 4's shape with budgets (us) to vary.
std::vector<TaskRow> pi4_like(std::int64_t detect_us, std::int64_t motion_us, int motion_phase) {
  return {
      {TaskId::kCapture, "capture", 1, 0, 1000, 0},  {TaskId::kDetect, "detect", 2, 0, detect_us, 1},
      {TaskId::kMotion, "motion", 2, motion_phase, motion_us, 2}, {TaskId::kTrack, "track", 1, 0, 1000, 3},
      {TaskId::kPlan, "plan", 3, 0, 6000, 4},        {TaskId::kDecide, "decide", 1, 0, 500, 5},
      {TaskId::kLog, "log", 1, 0, 1000, 6},
  };
}

}  // namespace

TEST_CASE("timetable: every frame of the cycle fits the camera period less the margin, or the table is refused") {
  // Taking turns: frame 0 holds capture + detect + track + plan + decide +
  // log = 29,500 us, with the scheduler's 100 us 29,600 of 30,000.
  std::vector<TaskRow> rows = pi4_like(20000, 20000, 1);
  loom::fw::TimetableCheck c = loom::fw::check_timetable(rows.data(), rows.size(), 30.0);
  CHECK(c.ok());
  CHECK(c.frame_allowance_us == 30000);
  CHECK(c.worst_frame_us == 29600);
  CHECK(c.worst_frame == 0);

  // The same budgets on the same frame (both phase 0): 49,600 us in a
  // 33,333 us period.
  rows = pi4_like(20000, 20000, 0);
  c = loom::fw::check_timetable(rows.data(), rows.size(), 30.0);
  CHECK(c.error == TimetableError::kOverPeriod);
  CHECK(c.worst_frame_us == 49600);
  CHECK(std::string(loom::fw::to_string(c.error)).find("exceed the camera period") != std::string::npos);
  // ... which fits a 15 Hz camera (60,000 us allowed).
  CHECK(loom::fw::check_timetable(rows.data(), rows.size(), 15.0).ok());

  // 401 us more on detect's frame is over by 1 us.
  rows = pi4_like(20401, 20000, 1);
  c = loom::fw::check_timetable(rows.data(), rows.size(), 30.0);
  CHECK(c.error == TimetableError::kOverPeriod);
  CHECK(c.worst_frame_us == 30001);

  // The fullest frame is found wherever it is in the 6-frame cycle: motion
  // heavier than detect puts it on frame 3 (motion's phase 1 meets plan's 0 every 6).
  rows = pi4_like(15000, 20400, 1);
  c = loom::fw::check_timetable(rows.data(), rows.size(), 30.0);
  CHECK(c.ok());
  CHECK(c.worst_frame == 3);
  CHECK(c.worst_frame_us == 1000 + 20400 + 1000 + 6000 + 500 + 1000 + 100);
}

TEST_CASE("timetable: malformed rows are refused with their reason") {
  std::vector<TaskRow> rows = pi4_like(20000, 20000, 2);  // phase 2 of a 2-frame cycle
  CHECK(loom::fw::check_timetable(rows.data(), rows.size(), 30.0).error == TimetableError::kBadPhase);
  rows = pi4_like(20000, 20000, 1);
  rows[1].frames_per_run = 0;
  CHECK(loom::fw::check_timetable(rows.data(), rows.size(), 30.0).error == TimetableError::kBadFramesPerRun);
  rows = pi4_like(0, 20000, 1);
  CHECK(loom::fw::check_timetable(rows.data(), rows.size(), 30.0).error == TimetableError::kBadBudget);
  rows = pi4_like(20000, 20000, 1);
  rows[2].id = TaskId::kDetect;
  CHECK(loom::fw::check_timetable(rows.data(), rows.size(), 30.0).error == TimetableError::kTaskTwice);
  CHECK(loom::fw::check_timetable(rows.data(), rows.size() - 1, 30.0).error == TimetableError::kWrongTaskCount);
  rows = pi4_like(20000, 20000, 1);
  CHECK(loom::fw::check_timetable(rows.data(), rows.size(), 0.0).error == TimetableError::kBadCameraRate);
  CHECK(loom::fw::check_timetable(rows.data(), rows.size(), 0.0 / 0.0).error == TimetableError::kBadCameraRate);
  // Rates whose cycle (least common multiple) is longer than the walk allows.
  rows[1].frames_per_run = 7;
  rows[2].frames_per_run = 11;
  rows[2].phase_frames = 1;
  rows[4].frames_per_run = 13;  // 7 * 11 * 13 = 1001 frames: refused
  CHECK(loom::fw::check_timetable(rows.data(), rows.size(), 30.0).error == TimetableError::kCycleTooLong);
}

TEST_CASE("timetable: every shipped board's table fits its camera, and names every task once") {
  for (const loom::fw::BoardProfile& b : loom::fw::kBoardProfiles) {
    CAPTURE(b.name);
    const loom::fw::TimetableCheck c = loom::fw::check_timetable(b.rows, b.row_count, b.camera_rate_hz);
    CHECK(c.ok());
    CHECK(c.worst_frame_us <= c.frame_allowance_us);
    CHECK(loom::fw::find_board_profile(b.name) == &b);
    CHECK(std::strstr(loom::fw::kBoardProfileChoices, b.name) != nullptr);
  }
  CHECK(loom::fw::find_board_profile("pi9") == nullptr);
  CHECK(loom::fw::find_board_profile(nullptr) == nullptr);
  // The Pi 4's perception tasks take turns at half the camera rate.
  const loom::fw::BoardProfile& pi4 = loom::fw::board_profile(loom::fw::BoardId::kPi4);
  const TaskRow& detect = loom::fw::task_row(pi4.rows, pi4.row_count, TaskId::kDetect);
  const TaskRow& motion = loom::fw::task_row(pi4.rows, pi4.row_count, TaskId::kMotion);
  CHECK(detect.frames_per_run == 2);
  CHECK(motion.frames_per_run == 2);
  CHECK(detect.phase_frames != motion.phase_frames);
}

namespace {

struct Ran {
  const loom::hal::SteppedClock* clock;
  std::vector<std::int64_t> at_us;
};
void note(void* self) {
  auto* r = static_cast<Ran*>(self);
  r->at_us.push_back(r->clock->now_us());
}

}  // namespace

TEST_CASE("scheduler: a task's phase puts it on the frames its twin leaves; the tolerance keeps it there") {
  loom::hal::SteppedClock clock;
  Ran even{&clock, {}}, odd{&clock, {}};
  // 30 Hz ticks of 33,333 us (the period rounded down) against 66,667 us
  // intervals: without the tolerance the grid drifts a microsecond a run
  // against the ticks and a task slips onto its twin's frame.
  const loom::fw::Task tasks[] = {
      // function  context  name    rate_hz  budget_us  priority  phase_us
      {&note,      &even,   "even", 15.0,    1000,      0,        0},
      {&note,      &odd,    "odd",  15.0,    1000,      1,        33333},
  };
  loom::fw::Scheduler s(clock, clock);
  REQUIRE(s.init(tasks, 33333 / 2).ok());
  const int ticks = 600;
  for (int i = 0; i < ticks; ++i) {
    s.tick(33333);
    clock.advance_us(33333);
  }
  REQUIRE(even.at_us.size() == ticks / 2);
  REQUIRE(odd.at_us.size() == ticks / 2);
  for (std::size_t k = 0; k < even.at_us.size(); ++k) {
    CHECK(even.at_us[k] == static_cast<std::int64_t>(2 * k) * 33333);
    CHECK(odd.at_us[k] == static_cast<std::int64_t>(2 * k + 1) * 33333);
  }
  CHECK(s.task_stats(0).slips == 0);
  CHECK(s.task_stats(1).max_late_us < 33333);

  // A phase of a whole interval or more is refused.
  loom::fw::Task bad[] = {{&note, &even, "even", 15.0, 1000, 0, 66667}};
  CHECK(s.init(bad).error == loom::fw::TableError::kBadPhase);
  bad[0].phase_us = -1;
  CHECK(s.init(bad).error == loom::fw::TableError::kBadPhase);
}

namespace {

// Frames of mid grey with texture, one per call, at 30 Hz.
class StripeCamera final : public loom::hal::Camera {
 public:
  StripeCamera(int w, int h, int frames) : w_(w), h_(h), frames_(frames) {}
  int width_px() const override { return w_; }
  int height_px() const override { return h_; }
  const char* last_error() const override { return ""; }
  loom::hal::CameraStatus next_frame(const loom::MutableGreyImage& dst, loom::hal::CameraFrame* out) override {
    if (next_ >= frames_) return loom::hal::CameraStatus::kEndOfStream;
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) dst.row(y)[x] = static_cast<std::uint8_t>(((x / 8 + y / 8 + next_) % 2) ? 200 : 60);
    out->image = loom::GreyImageView{dst.data, w_, h_, dst.stride_bytes};
    out->timestamp_us = static_cast<std::int64_t>(next_) * 1000000 / 30;
    out->sequence = static_cast<std::uint32_t>(next_);
    out->capture_index = next_;
    ++next_;
    return loom::hal::CameraStatus::kOk;
  }

 private:
  int w_, h_, frames_;
  int next_ = 0;
};

class TaskLog final : public loom::fw::TaskRunObserver {
 public:
  void before_task(std::size_t, const char*) override {}
  void after_task(std::size_t, const char* name) override { ran.emplace_back(tick, name); }
  int tick = 0;
  std::vector<std::pair<int, std::string>> ran;
};

class FrameCount final : public loom::fw::DetectionSink {
 public:
  void on_frame(const loom::hal::CameraFrame& frame, const loom::ExpansionResult&, loom::hal::VehicleCommand,
                const loom::fw::FrameState&) override {
    ids.push_back(frame.capture_index);
  }
  std::vector<std::int64_t> ids;
};

}  // namespace

TEST_CASE("app on the Pi 4's timetable: detect on even frames, motion on odd ones, every frame taken and logged") {
  const int frames = 60;
  StripeCamera camera(320, 240, frames);
  loom::hal::sim::RecordingAutopilot autopilot;
  loom::VehicleState state;
  state.valid = true;
  autopilot.set_state(state);
  loom::hal::SteppedClock clock;
  FrameCount sink;
  auto app = std::make_unique<loom::fw::DetectionApp>(clock, clock);
  loom::fw::AppConfig config;
  config.board = loom::fw::BoardId::kPi4;
  config.width_px = 320;
  config.height_px = 240;
  config.camera_rate_hz = 30.0;
  config.motion_enabled = true;
  REQUIRE_MESSAGE(app->init(config, &camera, &autopilot, &sink), app->error());
  TaskLog log;
  app->set_task_observer(&log);
  for (int i = 0; i < frames; ++i) {
    log.tick = i;
    app->tick();
    clock.advance_us(33333);
  }
  int detect_runs = 0, motion_runs = 0;
  for (const auto& [tick, name] : log.ran) {
    if (name == "detect") {
      ++detect_runs;
      CHECK(tick % 2 == 0);
    }
    if (name == "motion") {
      ++motion_runs;
      CHECK(tick % 2 == 1);
    }
  }
  CHECK(detect_runs == frames / 2);
  CHECK(motion_runs == frames / 2);
  // Each frame was taken by one of the two and logged; none dropped as busy.
  CHECK(static_cast<long long>(app->counters().frames_captured) == frames);
  CHECK(static_cast<long long>(app->counters().frames_dropped_busy) == 0);
  CHECK(static_cast<long long>(app->counters().motion_frames) == frames / 2);
  REQUIRE(sink.ids.size() == static_cast<std::size_t>(frames));
  for (int i = 0; i < frames; ++i) CHECK(sink.ids[std::size_t(i)] == i);

  // A camera faster than the table allows is refused at start-up.
  StripeCamera fast(320, 240, 1);
  auto refused = std::make_unique<loom::fw::DetectionApp>(clock, clock);
  config.camera_rate_hz = 60.0;
  CHECK_FALSE(refused->init(config, &fast, &autopilot, &sink));
  CHECK(std::string(refused->error()).find("camera period") != std::string::npos);
  // The development host's table at 30 Hz (written for its 15 Hz
  // simulations) is not a flight target: kept, and reported as not fitting.
  auto host = std::make_unique<loom::fw::DetectionApp>(clock, clock);
  config.board = loom::fw::BoardId::kWorkstation;
  config.camera_rate_hz = 30.0;
  REQUIRE_MESSAGE(host->init(config, &fast, &autopilot, &sink), host->error());
  CHECK(host->timetable().error == TimetableError::kOverPeriod);
  CHECK(host->timetable().worst_frame_us > host->timetable().frame_allowance_us);
}
