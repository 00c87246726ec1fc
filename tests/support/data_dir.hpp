// Where the tests read the real data (../shared/data): the build's default,
// or the LOOM_DATA_DIR environment variable when it is set. Pointing it at
// an empty folder runs the suite as a clone without ../shared beside it
// would (data tests skip, rendered tests use procedural textures):
//   LOOM_DATA_DIR=/nonexistent ctest --preset host-release
// Force-included into every test binary (tests/CMakeLists.txt), where
// the LOOM_DATA_DIR macro calls it.
#pragma once
#include <cstdlib>

inline const char* loom_test_data_dir() {
  const char* from_environment = std::getenv("LOOM_DATA_DIR");
  return from_environment != nullptr && *from_environment != '\0' ? from_environment : LOOM_DEFAULT_DATA_DIR;
}
