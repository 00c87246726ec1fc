// Build identity, printed at start-up by loom_sim replay.
#pragma once

namespace loom::fw {
const char* version_string();
}
