// Command-line overrides of the detector's configuration, shared by the
// host tools (--paper, --feature, --interval-frames, --interval-s,
// --ttc-threshold-s, --ratio, --area-threshold, --size-threshold,
// --relative-ttc-threshold-s, --camera-fov-diag-deg, --speed-mps,
// --no-vehicle-state, --detection-lead-s).
#pragma once
#include <string>

#include "algo/expansion/expansion_detector_config.hpp"
#include "host_sim/app/cli_args.hpp"

namespace loom::host {

// False with a reason for a value that does not parse or is out of range.
bool detector_config_from_args(const CliArgs& args, ExpansionDetectorConfig* config, std::string* error);

// The options above with their ranges, for CliArgs::check (README.md's
// command list, docs/size-expansion-detector.md).
inline constexpr OptionSpec kDetectorOptions[] = {
    flag_option("--paper", "the paper's configuration"),
    text_option("--feature", "sift, orb, brisk or akaze"),
    text_option("--sift-detector", "split (cv::SIFT's detector, octave -1's blurs as one filter of the input each) or opencv (cv::SIFT::detect, the default)"),
    int_option("--interval-frames", 1, 1000, "frames", "frames between the compared images"),
    // One way to choose the interval: with --interval-s the frame count is not used.
    conflicting(real_option("--interval-s", 0.001, 60, "s", "time between the compared images"), "--interval-frames"),
    real_option("--ttc-threshold-s", 0.001, 3600, "s", "time-to-contact threshold"),
    real_option("--ratio", 0.01, 1, "", "Lowe's match ratio"),
    real_option("--area-threshold", 0.01, 100, "", "area ratio threshold"),
    real_option("--size-threshold", 0.01, 100, "", "size ratio threshold"),
    real_option("--relative-ttc-threshold-s", 0, 3600, "s", "looming time-to-contact threshold, 0: off"),
    real_option("--camera-fov-diag-deg", 1, 179, "deg", "diagonal field of view of the camera"),
    flag_option("--no-in-path", "do not require the obstacle in the flight path"),
    real_option("--noise-sigmas", 0, 100, "sigmas", "noise test width, 0: off"),
    real_option("--fill-ttc-s", 0, 3600, "s", "closing test threshold when the object fills the ROI"),
    real_option("--fill-fraction", 0, 1, "", "fraction of the ROI that counts as filled"),
    real_option("--speed-mps", 0, 100, "m/s", "the speed a recording without telemetry was flown at (alarm time)"),
    flag_option("--no-vehicle-state", "ignore the vehicle state: the image-only rules"),
    real_option("--detection-lead-s", 0, 10, "s", "the detector's delay added to the alarm time's lead"),
};

}  // namespace loom::host
