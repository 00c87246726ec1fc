// Command-line overrides of the detector's configuration, shared by the
// host tools (--paper, --feature, --interval-frames, --interval-s,
// --ttc-threshold-s, --ratio, --area-threshold, --size-threshold,
// --relative-ttc-threshold-s, --camera-fov-deg).
#pragma once
#include <string>

#include "algo/expansion/expansion_detector_config.hpp"
#include "host_sim/app/cli_args.hpp"

namespace loom::host {

// False with a reason for a value that does not parse or is out of range.
bool detector_config_from_args(const CliArgs& args, ExpansionDetectorConfig* config, std::string* error);

// The option names above, for CliArgs::first_unknown lists.
extern const char* const kDetectorOptionNames[];
inline constexpr int kDetectorOptionCount = 14;

}  // namespace loom::host
