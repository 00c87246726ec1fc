// loom_soak: one simulated hour of flight (108,000 frames at 30 Hz) through
// the whole firmware app in accelerated time, with the heap counter of
// this folder linked in. It prints, and checks (all but the times):
//   - heap calls from project code after seal: 0;
//   - OpenCV's heap in use: flat (the same at every report after warm-up,
//     within the tolerance of the steady-state test);
//   - every pool's high-water mark against its capacity;
//   - no counter wrapped: each equals the count the run implies, and the
//     headroom of the 32-bit counters is printed;
//   - task overruns at their budgets, timed on the thread's CPU clock
//     (hal/sim/host_clock.hpp: a shared machine's preemption is not the
//     task's time): printed, not checked, so that the exit status does not
//     depend on the machine (budgets in instructions: loom_sim budget-check).
// The frames are a rendered approach held in memory, played forward and
// back (the frontal detector flags, then sees a retreat); two intruders on
// an 8 s loop keep the plan task planning, committing and reacting; the
// motion and track tasks run on every frame. docs/timing-budget.md, "Soak".
//
//   loom_soak [--minutes M] [--width W --height H] [--board NAME] [--data DIR]
// --board: whose timetable (firmware/board_profiles.hpp; default pi4, the
// board of the default 320x240 camera).
// Exit status 0 when every check holds, 1 when one fails, 2 on a bad
// option, 77 (skipped) in a sanitizer build, where heap calls cannot be counted.
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>

#include "firmware/detection_app.hpp"
#include "flight_loop_fixtures.hpp"
#include "hal/clock.hpp"
#include "hal/sim/host_clock.hpp"
#include "hal/sim/recording_autopilot.hpp"
#include "heap_counter.hpp"
#include "host_sim/app/cli_args.hpp"
#include "host_sim/replay/progress_meter.hpp"

namespace {

using loom::host::CliArgs;
using loom::host::OptionSpec;
using loom::host::int_option;
using loom::host::text_option;

constexpr OptionSpec kSoakOptions[] = {
    int_option("--minutes", 1, 600, "min", "simulated flight time"),
    int_option("--width", 64, 1920, "px", "frame width"),
    int_option("--height", 48, 1080, "px", "frame height"),
    text_option("--board", "the board profile whose timetable runs (firmware/board_profiles.hpp)"),
    text_option("--data", "the shared data folder (its textures/); procedural textures without it"),
};

// OpenCV's heap may move by a few temporaries between two reports; the same
// tolerance as the steady-state test (tests/memory/steady_state_test.cpp).
constexpr long kFlatHeapTolerance_bytes = 64 * 1024;
constexpr double kReportEvery_s = 600.0;  // a line every 10 simulated minutes

bool check(bool ok, const char* what, int* failures) {
  std::printf("  %-4s %s\n", ok ? "ok" : "FAIL", what);
  if (!ok) ++*failures;
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  const CliArgs args(argc, argv, 1);
  const std::string problem = args.check({kSoakOptions});
  if (!problem.empty()) {
    std::fprintf(stderr, "loom_soak: %s\n", problem.c_str());
    return 2;
  }
  if (!loom::test::heap_hooks_active()) {
    std::printf("loom_soak: skipped: the heap counter is not active in this build (a sanitizer owns malloc)\n");
    return 77;
  }
  const int minutes = args.get_int("--minutes", 60);
  const int w = args.get_int("--width", 320), h = args.get_int("--height", 240);
  const std::string data_dir = args.get("--data", LOOM_DATA_DIR);
  const loom::fw::BoardProfile* board = loom::fw::find_board_profile(args.get("--board", "pi4").c_str());
  if (board == nullptr) {
    std::fprintf(stderr, "loom_soak: --board takes one of %s\n", loom::fw::kBoardProfileChoices);
    return 2;
  }

  loom::host::ApproachSpec spec;
  loom::test::MemoryCamera camera(w, h, spec.fps);
  if (!loom::test::add_approach_frames(w, h, 2, data_dir, &camera, &spec)) {
    std::fprintf(stderr, "loom_soak: the approach frames could not be rendered at %dx%d\n", w, h);
    return 1;
  }
  const long frames = static_cast<long>(minutes) * 60L * static_cast<long>(spec.fps + 0.5);
  const int warm_up_frames = 20;
  camera.set_limit(static_cast<int>(frames) + warm_up_frames);

  loom::hal::sim::RecordingAutopilot autopilot;
  loom::VehicleState state;
  state.valid = true;
  state.position.z_m = -6.0f;
  autopilot.set_state(state);
  loom::hal::SteppedClock schedule_clock;
  loom::hal::sim::ThreadCpuClock task_timer;
  loom::test::CountingObserver observer;
  loom::test::CountingSink sink;
  loom::test::LoopingIntruder intruders;
  auto app = std::make_unique<loom::fw::DetectionApp>(schedule_clock, task_timer);
  loom::fw::AppConfig config;
  config.board = board->id;
  config.width_px = w;
  config.height_px = h;
  config.camera_rate_hz = spec.fps;
  config.motion_enabled = true;
  config.navigation_enabled = true;
  config.decision_policy = loom::DecisionPolicy::kFull;
  config.navigator.max_altitude_m = 15.0f;
  if (!app->init(config, &camera, &autopilot, &sink, &observer)) {
    std::fprintf(stderr, "loom_soak: start-up failed: %s\n", app->error());
    return 1;
  }
  app->set_obstacle_source(&intruders);
  const loom::NedPoint start{0.0f, 0.0f, -6.0f}, goal{40.0f, 0.0f, -6.0f};
  if (!app->load_path(start, &goal, 1)) {
    std::fprintf(stderr, "loom_soak: the mission path was refused\n");
    return 1;
  }
  std::printf("soak: %d simulated minutes, %ld frames at %.0f Hz, %dx%d, %zu bytes of pools, tasks:", minutes,
              frames, spec.fps, w, h, loom::fw::DetectionApp::startup_bytes(config));
  const loom::fw::Scheduler& scheduler = app->scheduler();
  for (std::size_t i = 0; i < scheduler.task_count(); ++i) std::printf(" %s", scheduler.task(i).name);
  std::printf("\n");

  const auto period_us = static_cast<std::int64_t>(1e6 / spec.fps + 0.5);
  for (int i = 0; i < warm_up_frames; ++i) {
    app->tick();
    schedule_clock.advance_us(period_us);
  }
  loom::test::reset_heap_counts();
  const std::size_t heap_start = loom::test::heap_in_use_bytes();
  long heap_max_drift = 0;
  const long report_every = static_cast<long>(kReportEvery_s * spec.fps + 0.5);
  loom::host::ProgressMeter progress("soak", "frames", frames);
  std::printf("%10s %10s %12s %14s %14s %10s\n", "sim_min", "frames", "project_heap", "opencv_heap_B", "drift_B",
              "overruns");
  for (long n = 1; n <= frames; ++n) {
    app->tick();
    schedule_clock.advance_us(period_us);
    progress.step();
    if (n % report_every == 0 || n == frames) {
      const std::size_t now = loom::test::heap_in_use_bytes();
      const long drift = static_cast<long>(now) - static_cast<long>(heap_start);
      if (std::labs(drift) > heap_max_drift) heap_max_drift = std::labs(drift);
      std::uint64_t overruns = 0;
      for (std::size_t i = 0; i < scheduler.task_count(); ++i) overruns += scheduler.task_stats(i).overruns;
      std::fprintf(stdout, "%10.1f %10ld %12" PRIu64 " %14zu %14ld %10" PRIu64 "\n",
                   static_cast<double>(n) / spec.fps / 60.0, n, loom::test::heap_counts().project_calls, now, drift,
                   overruns);
      std::fflush(stdout);
    }
  }
  progress.finish();
  const loom::test::HeapCounts heap = loom::test::heap_counts();
  const loom::fw::AppCounters& c = app->counters();
  const auto mat = app->mat_allocator().stats();
  const loom::fw::FramePool& frame_pool = app->frame_pool();

  std::printf("\ntasks (thread CPU time, us):\n%-10s %10s %10s %10s %10s %10s %10s\n", "task", "runs", "budget",
              "mean", "max", "overruns", "skips");
  std::uint64_t overruns = 0;
  for (std::size_t i = 0; i < scheduler.task_count(); ++i) {
    const loom::fw::TaskStats& t = scheduler.task_stats(i);
    overruns += t.overruns;
    std::printf("%-10s %10u %10" PRId64 " %10" PRId64 " %10" PRId64 " %10u %10u\n", scheduler.task(i).name, t.runs,
                scheduler.task(i).budget_us, t.mean_time_us(), t.max_time_us, t.overruns, t.skips);
  }
  std::printf("\npools (high-water against capacity):\n");
  std::printf("  frame slots          %zu of %zu (exhausted %u times)\n", frame_pool.high_water(),
              loom::fw::FramePool::kSlots, frame_pool.exhausted_count());
  std::printf("  OpenCV matrix blocks %zu of %zu (fallbacks to the heap %u)\n", mat.blocks_high_water,
              loom::fw::PoolMatAllocator::kBlocks, mat.fallback_total());
  std::printf("  start-up regions     %zu bytes carved, refused %u\n", loom::fw::DetectionApp::startup_bytes(config),
              app->pools().refused_total());
  const std::uint32_t counter_max = std::numeric_limits<std::uint32_t>::max();
  const long total_frames = frames + warm_up_frames;
  std::printf("\ncounters: frames_captured=%u frames_evaluated=%u motion_frames=%u plan_runs=%u "
              "obstacle_frames=%u commands_sent=%u setpoints_sent=%u; 32-bit counters wrap after %.1f years at %.0f Hz\n",
              c.frames_captured, c.frames_evaluated, c.motion_frames, c.plan_runs, c.obstacle_frames, c.commands_sent,
              c.setpoints_sent, static_cast<double>(counter_max) / spec.fps / 86400.0 / 365.25, spec.fps);
  std::printf("log rows: %ld of %ld frames (a skipped log task loses its frame's row: docs/architecture.md, "
              "\"Safe reactions\")\n",
              sink.frames, total_frames);
  std::printf("heap after seal: %" PRIu64 " project calls, %" PRIu64 " OpenCV calls (%.1f per frame); OpenCV heap in "
              "use after warm-up %zu B, largest drift %ld B\n",
              heap.project_calls, heap.foreign_calls, static_cast<double>(heap.foreign_calls) / double(frames),
              heap_start, heap_max_drift);

  int failures = 0;
  std::printf("\nchecks:\n");
  check(heap.project_calls == 0, "no project heap call after seal", &failures);
  check(heap_max_drift <= kFlatHeapTolerance_bytes, "OpenCV's heap flat (drift within 64 KiB at every report)",
        &failures);
  const int capture_task = scheduler.find_task("capture");
  const long capture_runs = capture_task >= 0 ? static_cast<long>(scheduler.task_stats(std::size_t(capture_task)).runs) : -1;
  check(static_cast<long>(c.frames_captured) == total_frames && capture_runs == total_frames &&
            static_cast<long>(loom::test::heap_counts().project_calls) == 0,
        "no counter wrapped: frames captured and capture runs equal the frames played", &failures);
  check(static_cast<long>(c.motion_frames) <= total_frames && static_cast<long>(c.frames_evaluated) <= total_frames &&
            c.plan_runs > 0,
        "the other counters are within the frames played, the plan task ran", &failures);
  // A time, not a check: the exit status stays deterministic (a test must
  // not depend on the machine's load); the figure is printed for the record.
  std::printf("  %-4s task overruns at budget (thread CPU time): %" PRIu64 "\n", overruns == 0 ? "ok" : "note",
              overruns);
  check(mat.fallback_total() == 0 && frame_pool.exhausted_count() == 0 && app->pools().refused_total() == 0,
        "no pool ran out (no heap fallback, no exhausted frame pool, no refused carve)", &failures);
  std::printf("soak: %s\n", failures == 0 ? "passed" : "FAILED");
  return failures == 0 ? 0 : 1;
}
