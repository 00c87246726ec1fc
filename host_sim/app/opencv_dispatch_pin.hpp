// budget-check counts OpenCV's kernels at their 128-bit baseline (SSE2),
// not at the widest vectors the counting host has.
//
// Why: OpenCV chooses its vector kernels at run time (CV_CPU_DISPATCH) by
// what the CPU reports. Under valgrind the same build then counts AVX2
// kernels on one host and SSE4.1 or SSE2 ones on another, so a committed
// baseline would only hold on the host that wrote it, and AVX2's 256-bit
// vectors take about half the instructions a board's 128-bit NEON does
// (measured: detect's SIFT +32 % on the max, +38 % on the mean, when
// pinned; docs/timing-budget.md, "Method"). OpenCV's own switch,
// the OPENCV_CPU_DISABLE environment variable, read when libopencv_core
// loads, turns the dispatched features off; the parent sets it for the
// workload it starts under callgrind, the workload checks it took effect.
// Host tool.
#pragma once
#include <string>

namespace loom::host {

inline constexpr const char* kOpenCvDispatchEnv = "OPENCV_CPU_DISABLE";

// The features above SSE2 this process's OpenCV may dispatch to, by
// OpenCV's names, comma-separated ("SSE3,SSSE3,...,AVX2"); the AVX-512
// ones are left out (valgrind does not run AVX-512 code, so OpenCV under it
// never sees them, and naming an unavailable feature makes it warn).
std::string opencv_dispatch_features_above_baseline();

// True when this process's OpenCV uses none of the features above SSE2;
// otherwise false with the ones it does use, comma-separated, in `on`.
// Off x86 both are empty / true: there the counts are the board ISA's own.
bool opencv_dispatch_at_baseline(std::string* on);

}  // namespace loom::host
