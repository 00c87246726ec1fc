// `loom_sim approach` (render a synthetic approach to a recording folder)
// and the demo (render, replay through the firmware app, report when the
// obstacle was detected against the true distance and time to contact).
#pragma once
#include "host_sim/app/cli_args.hpp"

namespace loom::host {

int run_approach_command(const CliArgs& args, const char* default_data_dir);
int run_demo(const CliArgs& args, const char* default_data_dir);

}  // namespace loom::host
