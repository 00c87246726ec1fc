// See motion_replay.hpp.
#include "host_sim/motion_replay.hpp"

#include <malloc.h>
#include <sys/stat.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "hal/sim/pgm_io.hpp"
#include "hal/sim/recorded_camera.hpp"

namespace loom::sim {

namespace {

// Bilinear 2x: destination pixel centre (x + 1/2) / 2 - 1/2 in the source.
void upscale2(const GreyImageView& src, const MutableGreyImage& dst) {
  for (int y = 0; y < dst.height_px; ++y) {
    const float sy = std::clamp((static_cast<float>(y) + 0.5f) * 0.5f - 0.5f, 0.0f,
                                static_cast<float>(src.height_px - 1));
    const int y0 = std::min(static_cast<int>(sy), src.height_px - 2);
    const float fy = sy - static_cast<float>(y0);
    std::uint8_t* out = dst.row(y);
    for (int x = 0; x < dst.width_px; ++x) {
      const float sx = std::clamp((static_cast<float>(x) + 0.5f) * 0.5f - 0.5f, 0.0f,
                                  static_cast<float>(src.width_px - 1));
      const int x0 = std::min(static_cast<int>(sx), src.width_px - 2);
      const float fx = sx - static_cast<float>(x0);
      const float top = src.at(x0, y0) * (1 - fx) + src.at(x0 + 1, y0) * fx;
      const float bottom = src.at(x0, y0 + 1) * (1 - fx) + src.at(x0 + 1, y0 + 1) * fx;
      out[x] = static_cast<std::uint8_t>(top * (1 - fy) + bottom * fy + 0.5f);
    }
  }
}

double thread_cpu_ms() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double quantile_of(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f != nullptr) std::fclose(f);
  }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

}  // namespace

bool run_motion_replay(const std::string& recording_dir, const std::string& out_dir, const MotionReplayConfig& config,
                       MotionReplayResult* result, std::string* error) {
  *result = MotionReplayResult{};
  RecordedCamera camera;
  RecordedCameraConfig camera_config;
  camera_config.frame_rate_hz = config.frame_rate_hz;
  const RecordingOpenResult opened = camera.open(recording_dir.c_str(), camera_config);
  if (!opened.ok()) {
    *error = opened.message;
    return false;
  }
  if (config.upscale != 1 && config.upscale != 2) {
    *error = "upscale must be 1 or 2";
    return false;
  }
  const int src_w = camera.width_px(), src_h = camera.height_px();
  const int w = src_w * config.upscale, h = src_h * config.upscale;
  result->width_px = w;
  result->height_px = h;
  ::mkdir(out_dir.c_str(), 0755);
  if (config.keep_freed_memory) {
    ::mallopt(M_MMAP_THRESHOLD, 64 << 20);
    ::mallopt(M_TRIM_THRESHOLD, 256 << 20);
  }

  // Start-up: every buffer now, none per frame.
  std::vector<std::uint8_t> raw(std::size_t(src_w) * std::size_t(src_h)), big(std::size_t(w) * std::size_t(h));
  const std::size_t arena_bytes = MotionDetector::arena_bytes_needed(config.detector, w, h);
  if (arena_bytes == 0) {
    *error = "motion detector: unusable config or frame size";
    return false;
  }
  std::vector<std::byte> memory(arena_bytes);
  ByteArena arena(memory.data(), memory.size());
  auto detector = std::make_unique<MotionDetector>();
  if (!detector->init(config.detector, w, h, &arena)) {
    *error = "motion detector: init failed";
    return false;
  }
  arena.seal();
  auto tracker = std::make_unique<MultiTargetTracker>(config.tracker);
  auto detections = std::make_unique<MotionDetections>();
  auto reports = std::make_unique<TrackReports>();
  FixedVector<BoundingBox, static_cast<std::size_t>(cap::kMaxMotionClusters)> boxes;

  result->tracks_csv = out_dir + "/tracks.csv";
  File tracks(std::fopen(result->tracks_csv.c_str(), "w"));
  File dets(config.write_detections ? std::fopen((out_dir + "/detections.csv").c_str(), "w") : nullptr);
  File log(config.write_frame_log ? std::fopen((out_dir + "/motion_frames.csv").c_str(), "w") : nullptr);
  if (!tracks || (config.write_detections && !dets) || (config.write_frame_log && !log)) {
    *error = "cannot write under " + out_dir;
    return false;
  }
  std::fprintf(tracks.get(), "frame,track_id,x,y,w,h,vx,vy,state\n");
  if (dets) std::fprintf(dets.get(), "frame,x,y,w,h,vx,vy,points,score\n");
  if (log)
    std::fprintf(log.get(),
                 "frame,status,fit_status,corners,tracked,inliers,fit_rms_px,candidates,candidates_tracked,"
                 "moving_points,clusters,changed_pixels\n");
  const float back = 1.0f / static_cast<float>(config.upscale);
  const std::size_t total = config.max_frames > 0 ? std::min<std::size_t>(camera.frame_count(), std::size_t(config.max_frames))
                                                   : camera.frame_count();
  result->detect_ms.reserve(total);
  result->track_ms.reserve(total);
  result->total_ms.reserve(total);
  result->cpu_ms.reserve(total);
  MutableGreyImage raw_image{raw.data(), src_w, src_h, src_w};
  for (std::size_t i = 0; i < total; ++i) {
    hal::CameraFrame frame;
    const hal::CameraStatus cs = camera.next_frame(raw_image, &frame);
    if (cs == hal::CameraStatus::kEndOfStream) break;
    if (cs != hal::CameraStatus::kOk) continue;  // counted by the camera
    GreyImageView image = frame.image;
    if (config.upscale == 2) {
      const MutableGreyImage big_image{big.data(), w, h, w};
      upscale2(frame.image, big_image);
      image = big_image.view();
    }
    const double t_s = static_cast<double>(frame.timestamp_us) * 1e-6;
    MotionDiagnostics diag;
    const double cpu0 = thread_cpu_ms();
    const auto t0 = std::chrono::steady_clock::now();
    const MotionFrameStatus status = detector->process(image, t_s, detections.get(), &diag);
    const auto t1 = std::chrono::steady_clock::now();
    if (config.picture_frame >= 0 && frame.source_id == config.picture_frame)
      write_pgm((out_dir + "/b_" + std::to_string(config.picture_frame) + ".pgm").c_str(),
                detector->background_subtracted_image());
    boxes.clear();
    for (const MotionDetection& d : *detections) boxes.push_back(d.box());
    tracker->step(t_s, boxes.span(), reports.get());
    const auto t2 = std::chrono::steady_clock::now();
    result->cpu_ms.push_back(thread_cpu_ms() - cpu0);
    const double detect_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    const double track_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
    result->detect_ms.push_back(detect_ms);
    result->track_ms.push_back(track_ms);
    result->total_ms.push_back(detect_ms + track_ms);
    ++result->frames;
    ++result->status_counts[static_cast<int>(status)];
    result->detections += static_cast<int>(detections->size());
    const long long id = static_cast<long long>(frame.source_id);
    for (const TrackReport& r : *reports) {
      const double evidence = r.updated ? -1.0 : detector->changed_fraction(r.box());
      if (!report_track(r, evidence, config.reporting)) {
        ++result->hidden_coasting_rows;
        continue;
      }
      std::fprintf(tracks.get(), "%lld,%u,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%s\n", id, r.id,
                   (r.cx_px - r.w_px / 2) * back, (r.cy_px - r.h_px / 2) * back, r.w_px * back, r.h_px * back,
                   r.vx_pxps * back, r.vy_pxps * back, r.updated ? "confirmed" : "coasting");
      ++result->track_rows;
    }
    if (dets)
      for (const MotionDetection& d : *detections)
        std::fprintf(dets.get(), "%lld,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%d,%.3f\n", id, d.x_px * back, d.y_px * back,
                     d.w_px * back, d.h_px * back, d.vx_pxps * back, d.vy_pxps * back, d.point_count, d.score);
    if (log)
      std::fprintf(log.get(), "%lld,%s,%s,%d,%d,%d,%.3f,%d,%d,%d,%d,%d\n", id, to_string(diag.status),
                   to_string(diag.fit_status), diag.corners, diag.tracked, diag.inliers, diag.fit_rms_px,
                   diag.candidates, diag.candidates_tracked, diag.moving_points, diag.clusters, diag.changed_pixels);
  }
  result->pyramid_reallocations = detector->pyramid_reallocations();
  result->tracker = tracker->counters();
  result->median_detect_ms = median_of(result->detect_ms);
  result->median_track_ms = median_of(result->track_ms);
  result->median_total_ms = median_of(result->total_ms);
  result->p95_total_ms = quantile_of(result->total_ms, 0.95);
  result->median_cpu_ms = median_of(result->cpu_ms);
  return true;
}

std::string motion_replay_summary(const MotionReplayResult& r) {
  char line[512];
  std::snprintf(line, sizeof line,
                "frames=%d %dx%d detect_ms=%.2f track_ms=%.3f total_ms=%.2f p95_ms=%.2f cpu_ms=%.2f detections=%d track_rows=%d "
                "hidden_coasting_rows=%d ok_frames=%d fit_failures=%d confirmations=%u pyramid_reallocations=%u",
                r.frames, r.width_px, r.height_px, r.median_detect_ms, r.median_track_ms, r.median_total_ms,
                r.p95_total_ms, r.median_cpu_ms, r.detections, r.track_rows, r.hidden_coasting_rows, r.status_counts[static_cast<int>(MotionFrameStatus::kOk)],
                r.status_counts[static_cast<int>(MotionFrameStatus::kBackgroundFitFailed)] +
                    r.status_counts[static_cast<int>(MotionFrameStatus::kTooFewCorners)] +
                    r.status_counts[static_cast<int>(MotionFrameStatus::kTooFewTracks)],
                r.tracker.confirmations, r.pyramid_reallocations);
  return line;
}

}  // namespace loom::sim
