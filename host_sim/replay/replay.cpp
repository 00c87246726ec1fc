#include "host_sim/replay/replay.hpp"

#include <cmath>
#include "host_sim/replay/progress_meter.hpp"
#include "host_sim/scoring/quantile.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

#include "firmware/budget_report.hpp"
#include "firmware/detection_app.hpp"
#include "algo/expansion/expansion_detector.hpp"
#include "firmware/version.hpp"
#include "hal/sim/host_clock.hpp"
#include "hal/sim/recorded_camera.hpp"
#include "hal/sim/recording_autopilot.hpp"
#include "hal/sim/taken_times.hpp"
#include "hal/sim/telemetry_csv.hpp"
#include "hal/sim/text_file.hpp"
#include "host_sim/replay/csv_detection_sink.hpp"
#include "host_sim/replay/output_files.hpp"

namespace loom::host {
namespace {

// The recorded camera as the app sees it, naming every refused frame (file
// and reason, RecordedCamera::last_error) as it happens: no heap, a line on
// `errors` and a count.
class ReportingCamera final : public hal::Camera {
 public:
  ReportingCamera(hal::sim::RecordedCamera* camera, std::FILE* errors) : camera_(camera), errors_(errors) {}
  int width_px() const override { return camera_->width_px(); }
  int height_px() const override { return camera_->height_px(); }
  hal::CameraStatus next_frame(const MutableGreyImage& destination, hal::CameraFrame* out) override {
    const hal::CameraStatus status = camera_->next_frame(destination, out);
    if (status == hal::CameraStatus::kError) {
      ++refused_;
      if (errors_ != nullptr) std::fprintf(errors_, "loom_sim replay: refused frame %s\n", camera_->last_error());
    }
    return status;
  }
  const char* last_error() const override { return camera_->last_error(); }
  int refused() const { return refused_; }

 private:
  hal::sim::RecordedCamera* camera_;
  std::FILE* errors_;
  int refused_ = 0;
};

fw::AppConfig replay_app_config(const ReplayOptions& options, const hal::sim::RecordedCamera& camera) {
  fw::AppConfig config;
  config.board = options.board;
  config.width_px = camera.width_px();
  config.height_px = camera.height_px();
  config.detector = options.detector;
  config.motion = options.motion;
  config.camera_rate_hz = options.frame_rate_hz;
  config.tick_budget_us = options.tick_budget_us;
  config.motion_enabled = options.motion_enabled;
  config.navigation_enabled = !options.mission.empty();
  if (config.navigation_enabled) config.decision_policy = options.decision_policy;
  if (options.rate_from_timestamps && camera.has_timestamps() && camera.frame_count() > 1) {
    // The nominal rate is that of the median step: frames lost in the
    // recording (long steps) do not slow it down as a mean over the span would.
    std::vector<double> steps_s;
    for (std::size_t i = 1; i < camera.frame_count(); ++i)
      steps_s.push_back(static_cast<double>(camera.frame_timestamp_us(i) - camera.frame_timestamp_us(i - 1)) * 1e-6);
    const double step_s = quantile_of(steps_s, 0.5);
    if (step_s > 0) config.camera_rate_hz = 1.0 / step_s;
  }
  return config;
}

void report_startup(const fw::AppConfig& config, const fw::DetectionApp& app, std::FILE* report) {
  std::fprintf(report, "start-up: %s, %zu bytes of pools for %dx%d, board %s\n", fw::version_string(),
               fw::DetectionApp::startup_bytes(config), config.width_px, config.height_px, app.board().name);
  const fw::TimetableCheck& t = app.timetable();
  if (!t.ok())
    std::fprintf(report,
                 "note: the %s timetable does not fit a %.1f Hz camera (%lld us due on its fullest frame, %lld us "
                 "allowed); replayed anyway, every task each tick\n",
                 app.board().name, config.camera_rate_hz, static_cast<long long>(t.worst_frame_us),
                 static_cast<long long>(t.frame_allowance_us));
  app.print_memory_map(report);
}

// Per-frame task times (host timer) for the median / p90 report.
struct FrameTimes {
  std::vector<double> detect_ms, motion_track_ms;
  std::vector<double> frame_ms;  // the whole tick (capture .. log) of each frame detect ran on
};

// Ticks the app one camera period at a time to the end of the recording
// (or max_frames), timing the frames that ran the tasks; progress on a
// terminal's stderr, counted in captured frames of the recording's total.
// With telemetry the autopilot has received, before each tick, what the
// link had delivered by the next frame's capture, or with taken.txt
// (`taken_us` not empty) by the time the flight's app took that frame.
FrameTimes run_frames(const ReplayOptions& options, std::int64_t period_us, const hal::sim::RecordedCamera& camera,
                      const std::vector<std::int64_t>& taken_us, hal::sim::RecordingAutopilot* autopilot,
                      hal::SteppedClock* schedule_clock, fw::DetectionApp* app) {
  const std::size_t recorded_frames = camera.frame_count();
  const fw::Scheduler& scheduler = app->scheduler();
  const int detect_task = scheduler.find_task("detect");
  const int motion_task = scheduler.find_task("motion");
  const int track_task = scheduler.find_task("track");
  FrameTimes times;
  const auto frame_limit = static_cast<std::uint32_t>(
      options.max_frames < 0 ? recorded_frames : static_cast<std::size_t>(std::max(options.max_frames, 0)));
  const long total_frames = frame_limit > 0 && frame_limit < recorded_frames ? long(frame_limit) : long(recorded_frames);
  ProgressMeter progress("replay", "frames", total_frames);
  while (!app->end_of_stream() && (frame_limit == 0 || app->counters().frames_captured < frame_limit)) {
    const std::uint32_t runs_before = detect_task >= 0 ? scheduler.task_stats(std::size_t(detect_task)).runs : 0;
    const std::uint32_t frames_before = app->counters().motion_frames;
    const std::uint32_t captured_before = app->counters().frames_captured;
    const std::size_t next = camera.position();
    if (next < recorded_frames) autopilot->advance_to(taken_us.empty() ? camera.frame_timestamp_us(next) : taken_us[next]);
    if (options.vehicle_state) autopilot->set_state(options.vehicle_state(1e-6 * double(schedule_clock->now_us())));
    const fw::TickResult tick = app->tick();
    schedule_clock->advance_us(period_us);
    progress.step(long(app->counters().frames_captured - captured_before));
    if (detect_task >= 0 && scheduler.task_stats(std::size_t(detect_task)).runs != runs_before) {
      times.detect_ms.push_back(1e-3 * double(scheduler.task_stats(std::size_t(detect_task)).last_time_us));
      times.frame_ms.push_back(1e-3 * double(tick.tick_time_us));
    }
    if (motion_task >= 0 && track_task >= 0 && app->counters().motion_frames != frames_before)
      times.motion_track_ms.push_back(1e-3 * double(scheduler.task_stats(std::size_t(motion_task)).last_time_us +
                                                    scheduler.task_stats(std::size_t(track_task)).last_time_us));
  }
  return times;
}

void summarise_times(const FrameTimes& times, ReplaySummary* summary) {
  summary->detect_median_ms = quantile_of(times.detect_ms, 0.5);
  summary->detect_p90_ms = quantile_of(times.detect_ms, 0.9);
  summary->frame_median_ms = quantile_of(times.frame_ms, 0.5);
  summary->frame_p90_ms = quantile_of(times.frame_ms, 0.9);
  summary->frame_max_ms = times.frame_ms.empty() ? 0.0 : *std::max_element(times.frame_ms.begin(), times.frame_ms.end());
  summary->motion_track_ms = times.motion_track_ms;
  summary->motion_track_median_ms = quantile_of(times.motion_track_ms, 0.5);
  summary->motion_track_p90_ms = quantile_of(times.motion_track_ms, 0.9);
}

void summarise_counters(const fw::DetectionApp& app, const CsvDetectionSink& sink, const fw::AppConfig& config,
                        ReplaySummary* summary) {
  const fw::AppCounters& c = app.counters();
  summary->frames = static_cast<int>(c.frames_captured);
  for (int i = 0; i < fw::kStateStatusCount; ++i) summary->frame_states[i] = static_cast<int>(c.frame_states[i]);
  summary->evaluated = static_cast<int>(c.frames_evaluated);
  summary->obstacle_frames = static_cast<int>(c.obstacle_frames);
  summary->hover_frames = static_cast<int>(c.hover_frames);
  summary->first_obstacle_frame = sink.first_obstacle_frame();
  summary->camera_errors = static_cast<int>(c.camera_errors);
  summary->dropped_frames = static_cast<int>(c.frames_lost);
  summary->capture_gaps = static_cast<int>(c.capture_gaps);
  summary->pictures = sink.pictures();
  summary->startup_bytes = fw::DetectionApp::startup_bytes(config);
  summary->ticks = app.scheduler().loop_stats().ticks;
  summary->tick_overruns = app.scheduler().loop_stats().tick_overruns;
  summary->motion_frames = static_cast<int>(c.motion_frames);
  summary->motion_failures = static_cast<int>(c.motion_failures);
  summary->coasting_held_back = static_cast<int>(c.coasting_held_back);
  summary->pyramid_reallocations = app.motion_detector().pyramid_reallocations();
  summary->refused_track_births = app.tracker().counters().refused_births;
}

void report_replay(const fw::DetectionApp& app, const ReplaySummary& summary, std::FILE* report) {
  const fw::AppCounters& c = app.counters();
  fw::print_budget_report(app.scheduler(), report);
  std::fprintf(report,
               "replay: frames=%d evaluated=%d obstacle_frames=%d hover_frames=%d camera_errors=%d "
               "dropped_busy=%u stale_hovers=%u pictures=%d first_obstacle_frame=%lld dropped_frames=%d "
               "capture_gaps=%d refused_frames=%d\n",
               summary.frames, summary.evaluated, summary.obstacle_frames, summary.hover_frames,
               summary.camera_errors, c.frames_dropped_busy, c.stale_hovers, summary.pictures,
               summary.first_obstacle_frame, summary.dropped_frames, summary.capture_gaps, summary.refused_frames);
  std::fprintf(report,
               "timing per frame (host): detect median %.2f ms p90 %.2f ms; motion+track median %.2f ms p90 %.2f ms "
               "(%u motion frames, %u without a background model, %u full LK searches after a failed "
               "prediction); tracks.csv rows=%d\n",
               summary.detect_median_ms, summary.detect_p90_ms, summary.motion_track_median_ms,
               summary.motion_track_p90_ms, c.motion_frames, c.motion_failures,
               app.motion_detector().prediction_fallbacks(), summary.track_rows);
  std::fprintf(report,
               "whole frame (capture .. log, one tick) median %.2f ms p90 %.2f ms max %.2f ms; tick overruns %u of %u "
               "ticks at the camera period\n",
               summary.frame_median_ms, summary.frame_p90_ms, summary.frame_max_ms, summary.tick_overruns,
               summary.ticks);
  if (summary.telemetry_samples > 0) {
    std::fprintf(report, "vehicle state (telemetry.csv, %d samples, %u taken, served by each frame's %s) per frame:",
                 summary.telemetry_samples, c.states_taken,
                 summary.served_by_take_time ? "take time (taken.txt)" : "capture time");
    for (int i = 0; i < fw::kStateStatusCount; ++i)
      std::fprintf(report, " %s=%d", fw::to_string(static_cast<fw::StateStatus>(i)), summary.frame_states[i]);
    std::fprintf(report, "\n");
  }
}

}  // namespace

std::string app_refusal(const fw::AppConfig& config, const char* app_error) {
  char why[256];
  return ExpansionDetector::config_problem(config.detector, config.width_px, config.height_px, why, sizeof why)
             ? std::string(why)
             : std::string(app_error);
}

bool run_replay(const ReplayOptions& options, ReplaySummary* summary, std::string* error) {
  // The range of `loom_sim replay --fps` (README.md): the frame period
  // becomes integer microseconds below.
  if (!(options.frame_rate_hz >= 1.0 && options.frame_rate_hz <= 1000.0)) {
    *error = "frame rate " + std::to_string(options.frame_rate_hz) + " Hz is outside 1 to 1000 Hz";
    return false;
  }
  hal::sim::RecordedCamera camera;
  hal::sim::RecordedCameraConfig camera_config;
  camera_config.frame_rate_hz = options.frame_rate_hz;
  const hal::sim::RecordingOpenResult opened = camera.open(options.recording_dir.c_str(), camera_config);
  if (!opened.ok()) {
    *error = opened.message;
    return false;
  }
  const fw::AppConfig config = replay_app_config(options, camera);

  // telemetry.csv, when the recording has one (docs/data-formats.md,
  // "telemetry.csv"): the vehicle's states, each served once received.
  std::vector<hal::sim::TelemetrySample> telemetry;
  const std::string telemetry_path = options.recording_dir + "/telemetry.csv";
  std::string telemetry_text;
  switch (hal::sim::read_text_file(telemetry_path, &telemetry_text, error)) {
    case hal::sim::TextFile::kAbsent: break;
    case hal::sim::TextFile::kBad: return false;
    case hal::sim::TextFile::kRead:
      if (!hal::sim::parse_telemetry_text(telemetry_text, telemetry_path, &telemetry, error)) return false;
      break;
  }
  const bool has_telemetry = !telemetry.empty();
  if (options.telemetry_latency_error_s != 0.0) {
    const auto shift_us = static_cast<std::int64_t>(std::llround(options.telemetry_latency_error_s * 1e6));
    for (hal::sim::TelemetrySample& t : telemetry) {
      t.state.timestamp_us -= shift_us;
      // Never received before it was sent.
      if (t.received_us < t.state.timestamp_us) t.received_us = t.state.timestamp_us;
    }
  }
  // taken.txt, when the recording has one (docs/data-formats.md, "taken.txt"):
  // the frames' take times, on the clock of timestamps.txt.
  std::vector<std::int64_t> taken_us;
  const std::string taken_path = options.recording_dir + "/taken.txt";
  std::string taken_text;
  switch (hal::sim::read_text_file(taken_path, &taken_text, error)) {
    case hal::sim::TextFile::kAbsent: break;
    case hal::sim::TextFile::kBad: return false;
    case hal::sim::TextFile::kRead: {
      if (!camera.has_timestamps()) {
        *error = taken_path + ": the take times need the capture times of timestamps.txt (on the same clock)";
        return false;
      }
      std::vector<std::int64_t> capture_us(camera.frame_count());
      for (std::size_t i = 0; i < capture_us.size(); ++i) capture_us[i] = camera.frame_timestamp_us(i);
      if (!hal::sim::parse_taken_text(taken_text, capture_us.data(), capture_us.size(), taken_path, &taken_us, error))
        return false;
      break;
    }
  }
  summary->served_by_take_time = !taken_us.empty();

  // Every output is checked before the run (docs/data-formats.md, "Output errors").
  CsvDetectionSink sink;
  if (!sink.open(options.out_dir, options.write_pictures, camera.width_px(), camera.height_px(), error, has_telemetry))
    return false;
  const std::string commands_path = options.out_dir + "/commands.csv";
  if (!output_path_usable(commands_path, error)) return false;
  ReportingCamera reporting_camera(&camera, options.errors);
  hal::sim::RecordingAutopilot autopilot;
  VehicleState state;
  state.valid = true;
  autopilot.set_state(options.vehicle_state ? options.vehicle_state(0.0) : state);
  if (has_telemetry) autopilot.set_telemetry(telemetry.data(), telemetry.size());
  summary->telemetry_samples = static_cast<int>(telemetry.size());
  hal::SteppedClock schedule_clock;
  hal::sim::HostMonotonicClock task_timer;
  fw::DetectionApp app(schedule_clock, task_timer);
  if (!app.init(config, &reporting_camera, &autopilot, &sink)) {
    *error = "start-up failed: " + app_refusal(config, app.error());
    return false;
  }
  if (options.report != nullptr) report_startup(config, app, options.report);
  if (!options.mission.empty() &&
      !app.load_path(options.mission.front(), options.mission.data() + 1, int(options.mission.size()) - 1)) {
    *error = "the app refused the mission";
    return false;
  }
  app.set_task_observer(options.task_observer);
  const auto period_us = static_cast<std::int64_t>(1e6 / config.camera_rate_hz + 0.5);
  summarise_times(run_frames(options, period_us, camera, taken_us, &autopilot, &schedule_clock, &app), summary);
  app.set_task_observer(nullptr);
  summary->track_rows = sink.track_rows();
  sink.close();
  const char* commands_problem = "";
  const bool commands_written = autopilot.write_csv(commands_path.c_str(), &commands_problem);
  summarise_counters(app, sink, config, summary);
  summary->refused_frames = reporting_camera.refused();
  if (options.report != nullptr) report_replay(app, *summary, options.report);
  if (sink.write_errors() > 0) {
    *error = sink.first_write_error();
    if (sink.write_errors() > 1) *error += " (" + std::to_string(sink.write_errors()) + " failed writes in all)";
    return false;
  }
  if (!commands_written) {
    *error = "cannot write " + commands_path + ": " + commands_problem;
    return false;
  }
  if (summary->refused_frames > 0 && summary->frames == 0) {
    *error = "every frame (" + std::to_string(summary->refused_frames) + ") was refused (named above)";
    return false;
  }
  if (summary->refused_frames > 0 && !options.skip_bad_frames) {
    *error = std::to_string(summary->refused_frames) + " of " + std::to_string(camera.frame_count()) +
             " frames refused (named above); --skip-bad-frames replays without them";
    return false;
  }
  return true;
}

}  // namespace loom::host
