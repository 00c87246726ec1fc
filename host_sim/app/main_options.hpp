// The option tables of the commands loom_sim's main runs itself: the demo
// (no command), replay and bench (README.md's command list), for
// CliArgs::check. In a header so that the unit tests and the command-line
// fuzz target (tests/fuzz/, docs/fuzzing.md) check the tables loom_sim uses.
#pragma once
#include "host_sim/app/cli_args.hpp"

namespace loom::host {

inline constexpr OptionSpec kDemoOptions[] = {
    text_option("--out", "the output folder"),
    int_option("--seed", 0, 4294967295.0, "", "scenario seed"),
};
inline constexpr OptionSpec kReplayOptions[] = {
    text_option("--recording", "the recording folder"),
    text_option("--out", "the output folder"),
    real_option("--fps", 1, 1000, "Hz", "the recording's frame rate"),
    flag_option("--no-pictures", "no detection pictures"),
    flag_option("--skip-bad-frames", "replay without the refused frames instead of failing"),
};
inline constexpr OptionSpec kBenchOptions[] = {
    text_option("--data", "the data folder"),
    int_option("--frames", 1, 100000, "frames", "synthetic frames to time"),
};

}  // namespace loom::host
