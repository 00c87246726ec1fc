// budget-check's pin of OpenCV's kernels to the SSE2 baseline
// (host_sim/app/opencv_dispatch_pin.hpp).
#include <doctest/doctest.h>

#include <cstdlib>
#include <string>

#include "host_sim/app/opencv_dispatch_pin.hpp"

TEST_CASE("opencv dispatch pin: the list names what OpenCV would dispatch to, AVX-512 left out; at baseline iff none") {
  const std::string list = loom::host::opencv_dispatch_features_above_baseline();
  std::string on;
  const bool at_baseline = loom::host::opencv_dispatch_at_baseline(&on);
  CHECK(list.find("AVX512") == std::string::npos);
  // What the process uses is what the list names, plus the AVX-512 ones.
  if (list.empty()) {
    CHECK((on.empty() || on.find("AVX512") == 0));
  } else {
    CHECK_FALSE(at_baseline);
    CHECK(on.compare(0, list.size(), list) == 0);
  }
  CHECK(at_baseline == on.empty());
  // This test process was not started with the variable (budget-check sets
  // it only for its workload), so on an x86-64 host with SSE3 the list is
  // not empty; on the boards (armhf, aarch64) there is nothing to pin.
  if (std::getenv(loom::host::kOpenCvDispatchEnv) == nullptr) {
#if defined(__x86_64__)
    CHECK(list.find("SSE3") == 0);
#else
    CHECK(list.empty());
#endif
  }
}
