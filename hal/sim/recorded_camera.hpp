// Simulation port: a camera that replays a recording folder (see
// docs/data-formats.md): frame_N.pgm in numeric order of N, optional
// labels.txt (one 0/1 per frame) and timestamps.txt (one time in seconds per
// frame). Everything that can be checked is checked once, at open(): the
// names, the order, every header, one common size within the frame-buffer
// capacity, the labels and the timestamps. After open(), next_frame() reads
// one file straight into the caller's buffer with no heap use; a file that
// went bad since open() is a counted dropped frame and the stream goes on.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "hal/sim/capacities.hpp"
#include "hal/camera.hpp"

namespace loom::hal::sim {

struct RecordedCameraConfig {
  // Used only when the folder has no timestamps.txt: frame_N is at
  // (N - N_first) / frame_rate_hz, N_first the smallest N. N is the capture
  // index (CameraFrame::capture_index), so numbers that skip are frames lost
  // in the recording: a gap in time. The data sets do not publish a rate, so
  // it is a parameter; it must be finite and > 0.
  double frame_rate_hz = 30.0;
};

enum class RecordingError : std::uint8_t {
  kOk,
  kBadConfig,       // frame_rate_hz not finite and > 0, or a null folder name
  kPathTooLong,     // folder name leaves no room in cap::kMaxPathChars
  kCannotList,      // opendir failed (missing folder, not a folder, no permission)
  kNoFrames,        // no frame_N.pgm in the folder
  kTooManyFrames,   // more than cap::kMaxRecordingFrames
  kDuplicateFrame,  // two names with the same N (frame_7.pgm and frame_007.pgm)
  kBadFrame,        // a header that read_pgm_info rejects
  kFrameTooLarge,   // larger than cap::kMaxImageWidth_px x kMaxImageHeight_px
  kMixedSizes,      // a frame whose size differs from the first frame's
  kBadLabels,       // labels.txt unreadable, a token other than 0/1, or a count mismatch
  kBadTimestamps,   // timestamps.txt unreadable, not numbers, not finite, not increasing, count mismatch;
                    // without it, frame numbers spanning more than 1e9 s at frame_rate_hz
};

const char* to_string(RecordingError error);

// What open() answers; the message names the offending file and why.
struct RecordingOpenResult {
  RecordingError error = RecordingError::kOk;
  std::string message;
  bool ok() const { return error == RecordingError::kOk; }
};

class RecordedCamera final : public hal::Camera {
 public:
  RecordedCamera() = default;

  // Lists and checks the folder; on failure the camera holds no recording
  // (frame_count() == 0, next_frame() answers kEndOfStream). May be called
  // again to open another recording.
  RecordingOpenResult open(const char* directory, const RecordedCameraConfig& config);

  int width_px() const override { return width_px_; }
  int height_px() const override { return height_px_; }
  // kOk with *out filled; kError (last_error() names the file and the reason,
  // dropped_frames() counts it, the next call moves on); kEndOfStream at the
  // end, and also when no recording is open.
  hal::CameraStatus next_frame(const MutableGreyImage& destination, hal::CameraFrame* out) override;
  const char* last_error() const override { return last_error_; }

  bool is_open() const { return !frames_.empty(); }
  std::size_t frame_count() const { return frames_.size(); }
  // The N of frame_N for the i-th frame in replay order (i < frame_count()).
  std::int64_t frame_id(std::size_t i) const { return frames_[i].id; }
  std::int64_t frame_timestamp_us(std::size_t i) const { return frames_[i].timestamp_us; }
  // -1 without labels.txt.
  int frame_label(std::size_t i) const { return frames_[i].label; }
  bool has_labels() const { return has_labels_; }
  bool has_timestamps() const { return has_timestamps_; }
  // Frames whose file could not be read at next_frame() time.
  std::uint32_t dropped_frames() const { return dropped_frames_; }
  // Folder entries that are not frames, not labels.txt/timestamps.txt and not
  // "."/"..": e.g. frame_x.pgm, frame_.pgm, frame_-1.pgm, truth.csv.
  std::uint32_t ignored_names() const { return ignored_names_; }
  // Position of the next frame next_frame() will try (0 .. frame_count()).
  std::size_t position() const { return next_index_; }

 private:
  struct FrameEntry {
    std::int64_t id = 0;            // the N of frame_N
    std::int64_t timestamp_us = 0;
    std::int8_t label = -1;
    std::uint8_t digit_count = 0;   // of N as written, so frame_007 is rebuilt with its zeros
  };

  void close();
  // open()'s steps, in order; each answers kOk or the failure open() returns
  // (open() then closes the camera).
  RecordingOpenResult load(const char* directory, const RecordedCameraConfig& config);
  static RecordingOpenResult list_frames(const char* directory, const std::string& folder,
                                         std::vector<FrameEntry>* frames, std::uint32_t* ignored);
  static RecordingOpenResult order_frames(const std::string& folder, std::vector<FrameEntry>* frames);
  RecordingOpenResult check_headers();
  RecordingOpenResult read_labels(const std::string& labels_path);
  RecordingOpenResult read_timestamps(const std::string& times_path, const std::string& folder, double frame_rate_hz);
  RecordingOpenResult timestamps_from_numbers(const std::string& folder, double frame_rate_hz);
  void build_frame_path(const FrameEntry& frame);
  void set_error(const char* reason);

  std::vector<FrameEntry> frames_;  // sized once, at open()
  int width_px_ = 0;
  int height_px_ = 0;
  bool has_labels_ = false;
  bool has_timestamps_ = false;
  std::size_t next_index_ = 0;
  std::uint32_t delivered_ = 0;
  std::uint32_t dropped_frames_ = 0;
  std::uint32_t ignored_names_ = 0;
  // "<folder>/" is kept in path_ from open(); next_frame() writes the file
  // name after it, so building a path never touches the heap.
  char path_[cap::kMaxPathChars] = {};
  std::size_t prefix_chars_ = 0;
  char last_error_[cap::kMaxPathChars + cap::kMaxLogLineChars] = {};
};

}  // namespace loom::hal::sim
