// Build identity printed at start-up.
#pragma once

namespace loom::fw {
const char* version_string();
}
