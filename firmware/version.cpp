#include "firmware/version.hpp"

namespace loom::fw {
const char* version_string() { return "loom 0.1.0"; }
}  // namespace loom::fw
