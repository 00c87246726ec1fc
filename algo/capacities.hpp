// The one place where the module's fixed capacities live.
//
// Every container and pool in algo/, hal/ and firmware/ is sized from these
// names; units are in the names. Changing a capacity changes the memory map
// printed at start-up (firmware/memory_map) and nothing else.
#pragma once
#include <cstddef>

namespace loom::cap {

// Frames.
inline constexpr int kMaxImageWidth_px = 1280;
inline constexpr int kMaxImageHeight_px = 960;
inline constexpr std::size_t kMaxImageBytes = std::size_t(kMaxImageWidth_px) * kMaxImageHeight_px;

// Size-expansion detector (seed 000, Algorithm 1).
inline constexpr int kMaxKeypointsPerFrame = 768;     // strongest kept, by response
inline constexpr int kMaxDescriptorBytes = 128 * 4;   // SIFT: 128 floats; binary ones are shorter
inline constexpr int kFeatureHistoryFrames = 12;      // ring of described frames; bounds the interval
inline constexpr int kMaxMatches = kMaxKeypointsPerFrame;
inline constexpr int kDetectionHistoryFrames = 8;     // hysteresis window
inline constexpr int kMaxPairwiseSamples = 4096;      // point pairs for the pairwise scale
inline constexpr int kMaxConsensusSets = 6;           // expansion sets peeled off per pair of frames

// Firmware.
inline constexpr int kMaxTasks = 16;
inline constexpr int kMaxMemoryRegions = 32;          // named regions carved at start-up (memory map rows)
inline constexpr int kFramePoolSlots = 3;             // capture, processing, spare
inline constexpr int kMatPoolBlocks = 8;              // OpenCV matrices from the sealed pool
inline constexpr std::size_t kMatPoolBlockBytes = std::size_t(kMaxKeypointsPerFrame) * kMaxDescriptorBytes;

// Logging / telemetry.
inline constexpr int kMaxLogLineChars = 256;
inline constexpr int kMaxCommandLogEntries = 4096;    // recording autopilot (simulation port)

// Simulation port (hal/sim). A recording longer than this is refused at open
// rather than truncated: 20000 frames is 11 minutes at 30 Hz, far beyond the
// development sequences (at most 400 frames).
inline constexpr int kMaxRecordingFrames = 20000;
// Longest file path the simulation port builds without the heap (folder +
// "/frame_N.pgm"); a longer recording folder is refused at open.
inline constexpr int kMaxPathChars = 1024;

// Mission path (seed 000, section 4, Eq. 10-12; algo/mission_path.hpp). The
// predefined waypoints plus the detour and rejoin waypoints inserted after an
// avoidance (at most two pending at a time: a new plan replaces the old).
// A mission longer than this is refused at load, an insertion without room
// is refused and counted (MissionPath::refused_insertions).
inline constexpr int kMaxMissionWaypoints = 64;

// Moving obstacles (seed 001, section III; issue 4). Corners tracked by
// Lucas-Kanade per frame, background-motion inliers, candidate (moving)
// points after pruning, clusters (one box each) and tracks. A frame with
// more corners keeps the strongest; more clusters than room keeps the
// largest; a full track table refuses new tracks (counted).
inline constexpr int kMaxFlowPoints = 800;
inline constexpr int kMaxMovingPoints = 400;
inline constexpr int kMaxMotionClusters = 32;
inline constexpr int kMaxTracks = 32;
inline constexpr int kRansacMaxIterations = 500;

}  // namespace loom::cap
