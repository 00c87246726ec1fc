// ctest sets LOOM_UNDER_EMULATION=1 for cross builds run under qemu-user
// (tests/CMakeLists.txt). There, heavy data tests run a reduced set: the
// point is that the aarch64 code runs and agrees, while the figures are
// measured by the host build on the full set. Each reduction says so.
#pragma once
#include <cstdlib>
#include <cstring>

namespace loom::test {

inline bool under_emulation() {
  const char* v = std::getenv("LOOM_UNDER_EMULATION");
  return v != nullptr && std::strcmp(v, "1") == 0;
}

}  // namespace loom::test
