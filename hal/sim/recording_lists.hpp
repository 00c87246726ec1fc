// The text of a recording's labels.txt and timestamps.txt, parsed
// (docs/data-formats.md, "labels.txt" and "timestamps.txt"): white-space
// separated tokens, exactly one per frame in replay order. RecordedCamera
// reads the files and hands their text here; the fuzz targets call these
// directly (tests/fuzz/, docs/fuzzing.md). Part of open(), which may
// allocate: std::string and std::vector.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace loom::hal::sim {

// Beyond ~31 years a time in seconds is a unit mistake, and microseconds of it
// would no longer be exact in a double.
inline constexpr double kMaxAbsTimestamp_s = 1e9;

// labels.txt: each token exactly "0" or "1". On success (*labels)[i] is 0
// or 1 for frame i. False with the reason in *problem, which starts with
// `path` (the file's name, for the message): a count other than
// frame_count, or the first token that is not 0/1.
bool parse_labels_text(const std::string& text, std::size_t frame_count, const std::string& path,
                       std::vector<std::int8_t>* labels, std::string* problem);

// timestamps.txt: each token a whole strtod number, finite, at most
// kMaxAbsTimestamp_s in magnitude, rounded to microseconds and strictly
// greater than the one before. On success (*times_us)[i] is frame i's
// time. False with the reason in *problem (starting with `path`).
bool parse_timestamps_text(const std::string& text, std::size_t frame_count, const std::string& path,
                           std::vector<std::int64_t>* times_us, std::string* problem);

}  // namespace loom::hal::sim
