// ctest sets LOOM_UNDER_EMULATION=1 for cross builds run under qemu-user
// (tests/CMakeLists.txt), and sanitizer builds define LOOM_SANITIZED. In
// both, heavy data tests run a reduced set: the point there is that the
// aarch64 code runs and agrees, or that the same paths are memory-clean,
// while the figures are measured by the host release build on the full
// set. Each reduction says so in its test output. LOOM_REDUCED_RUN=1 asks
// for the same reduced set in any build: tests/run_all.sh sets it for the
// release suite's second pass without ../shared, whose point is the skips
// and the procedural-texture paths, not the figures again.
#pragma once
#include <cstdlib>
#include <cstring>

namespace loom::test {

inline bool environment_flag(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && std::strcmp(v, "1") == 0;
}

inline bool under_emulation() { return environment_flag("LOOM_UNDER_EMULATION"); }

inline bool reduced_data_run() {
#if defined(LOOM_SANITIZED)
  return true;
#else
  return under_emulation() || environment_flag("LOOM_REDUCED_RUN");
#endif
}

}  // namespace loom::test
