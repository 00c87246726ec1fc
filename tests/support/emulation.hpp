// ctest sets LOOM_UNDER_EMULATION=1 for cross builds run under qemu-user
// (tests/CMakeLists.txt), and sanitizer builds define LOOM_SANITIZED. In
// both, heavy data tests run a reduced set: the point there is that the
// aarch64 code runs and agrees, or that the same paths are memory-clean,
// while the figures are measured by the host release build on the full
// set. Each reduction says so in its test output.
#pragma once
#include <cstdlib>
#include <cstring>

namespace loom::test {

inline bool under_emulation() {
  const char* v = std::getenv("LOOM_UNDER_EMULATION");
  return v != nullptr && std::strcmp(v, "1") == 0;
}

inline bool reduced_data_run() {
#if defined(LOOM_SANITIZED)
  return true;
#else
  return under_emulation();
#endif
}

}  // namespace loom::test
