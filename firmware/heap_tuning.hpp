// Start-up tuning of the C library's heap for the foreign code the module
// calls (OpenCV). The project itself allocates nothing after seal; OpenCV's
// GFTT and Lucas-Kanade take a few hundred KB of scratch every frame, above
// glibc's 128 KB mmap threshold, so each frame would map, page-fault and
// unmap it: 13 ms instead of 7.5 ms a 640x480 frame on the development
// host (docs/moving-obstacles.md). Raising the thresholds once at start-up
// keeps that memory in the heap and reuses it, frame after frame.
// Elsewhere than glibc this does nothing.
#pragma once

namespace loom::fw {

// Returns true when the thresholds were set (glibc), false otherwise.
bool keep_freed_heap_memory();

}  // namespace loom::fw
