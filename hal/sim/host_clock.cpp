// See host_clock.hpp. hal/ may call the OS; algo/ never does.
#include "hal/sim/host_clock.hpp"

#include <time.h>

namespace loom::hal::sim {

std::int64_t HostMonotonicClock::now_us() const {
  timespec now{};
  // clock_gettime fails only with EINVAL (no such clock) or EFAULT (bad
  // pointer), neither possible here; 0 marks that impossible case.
  if (::clock_gettime(CLOCK_MONOTONIC, &now) != 0) return 0;
  return static_cast<std::int64_t>(now.tv_sec) * 1000000 + now.tv_nsec / 1000;
}

std::int64_t ThreadCpuClock::now_us() const {
  timespec now{};
  if (::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now) != 0) return 0;  // as above
  return static_cast<std::int64_t>(now.tv_sec) * 1000000 + now.tv_nsec / 1000;
}

}  // namespace loom::hal::sim
