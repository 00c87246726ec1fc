// Fuzz target: a recording's labels.txt and timestamps.txt
// (hal/sim/recording_lists.hpp, the parsers RecordedCamera::open() uses;
// docs/data-formats.md). Input: byte 0 picks the file (even: labels.txt,
// odd: timestamps.txt), bytes 1-2 the frame count (0 to 65535, little
// endian), the rest is the file's text.
// Contract checked:
//   - a refusal has a reason that names the file;
//   - accepted labels: one per frame, each 0 or 1, and written back as
//     text they parse to the same labels;
//   - accepted times: one per frame, strictly increasing, within
//     kMaxAbsTimestamp_s, and written back in seconds with six decimals
//     they parse to the same microseconds.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "hal/sim/recording_lists.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

constexpr std::size_t kPrefixBytes = 3;

void check_labels(const std::string& text, std::size_t frames) {
  const std::string path = "rec/labels.txt";
  std::vector<std::int8_t> labels;
  std::string problem;
  if (!loom::hal::sim::parse_labels_text(text, frames, path, &labels, &problem)) {
    LOOM_FUZZ_CHECK(problem.rfind(path + ": ", 0) == 0, "a refusal names labels.txt");
    LOOM_FUZZ_CHECK(problem.size() > path.size() + 2, "a refusal has a reason");
    return;
  }
  LOOM_FUZZ_CHECK(labels.size() == frames, "one label per frame");
  std::string again_text;
  for (std::int8_t label : labels) {
    LOOM_FUZZ_CHECK(label == 0 || label == 1, "a label is 0 or 1");
    again_text += label == 1 ? "1\n" : "0\n";
  }
  std::vector<std::int8_t> again;
  LOOM_FUZZ_CHECK(loom::hal::sim::parse_labels_text(again_text, frames, path, &again, &problem),
                  "accepted labels written back parse again");
  LOOM_FUZZ_CHECK(again == labels, "the same labels again");
}

void check_times(const std::string& text, std::size_t frames) {
  const std::string path = "rec/timestamps.txt";
  std::vector<std::int64_t> times_us;
  std::string problem;
  if (!loom::hal::sim::parse_timestamps_text(text, frames, path, &times_us, &problem)) {
    LOOM_FUZZ_CHECK(problem.rfind(path + ": ", 0) == 0, "a refusal names timestamps.txt");
    LOOM_FUZZ_CHECK(problem.size() > path.size() + 2, "a refusal has a reason");
    return;
  }
  LOOM_FUZZ_CHECK(times_us.size() == frames, "one time per frame");
  const double limit_us = loom::hal::sim::kMaxAbsTimestamp_s * 1e6;
  std::string again_text;
  for (std::size_t i = 0; i < times_us.size(); ++i) {
    LOOM_FUZZ_CHECK(double(times_us[i]) >= -limit_us && double(times_us[i]) <= limit_us, "a time within 1e9 s");
    LOOM_FUZZ_CHECK(i == 0 || times_us[i] > times_us[i - 1], "times strictly increase");
    char seconds[48];
    const std::int64_t magnitude = times_us[i] < 0 ? -times_us[i] : times_us[i];
    std::snprintf(seconds, sizeof seconds, "%s%lld.%06lld\n", times_us[i] < 0 ? "-" : "",
                  static_cast<long long>(magnitude / 1000000), static_cast<long long>(magnitude % 1000000));
    again_text += seconds;
  }
  std::vector<std::int64_t> again;
  LOOM_FUZZ_CHECK(loom::hal::sim::parse_timestamps_text(again_text, frames, path, &again, &problem),
                  "accepted times written back parse again");
  LOOM_FUZZ_CHECK(again == times_us, "the same microseconds again");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < kPrefixBytes) return 0;
  const std::size_t frames = std::size_t{data[1]} | (std::size_t{data[2]} << 8);
  const std::string text(reinterpret_cast<const char*>(data) + kPrefixBytes, size - kPrefixBytes);
  if (data[0] % 2 == 0)
    check_labels(text, frames);
  else
    check_times(text, frames);
  return 0;
}
