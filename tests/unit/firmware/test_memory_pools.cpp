// The firmware memory region: carving, exhaustion, seal, the memory map and
// the frame slots (docs/scheduler.md, "Memory pools").
#include <doctest/doctest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>

#include "firmware/memory_pools.hpp"

namespace {

using loom::fw::FramePool;
using loom::fw::MemoryPools;

std::uintptr_t address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

}  // namespace

TEST_CASE("carving until the region is exhausted refuses the request that does not fit, and counts it") {
  alignas(64) std::byte memory[1024];
  MemoryPools pools(memory, sizeof(memory));
  const std::size_t chunk_bytes = 300;
  int carved = 0;
  while (pools.carve("chunk", chunk_bytes, 16) != nullptr) ++carved;
  CHECK(carved == static_cast<int>(sizeof(memory) / chunk_bytes));
  CHECK(pools.refused_out_of_room() == 1);
  CHECK(pools.regions().size() == static_cast<std::size_t>(carved));
  CHECK(pools.used_bytes() <= pools.size_bytes());
  // What still fits is still given.
  CHECK(pools.carve("rest", pools.size_bytes() - pools.used_bytes(), 1) != nullptr);
  CHECK(pools.used_bytes() == pools.size_bytes());
}

TEST_CASE("carved regions are aligned, disjoint and recorded with their name, offset and size") {
  alignas(64) std::byte memory[4096];
  MemoryPools pools(memory, sizeof(memory));
  void* a = pools.carve("a", 10, 1);
  void* b = pools.carve("b", 100, 64);
  auto floats = pools.carve_array<float>("floats", 7);
  REQUIRE(a != nullptr);
  REQUIRE(b != nullptr);
  REQUIRE(floats.size() == 7);
  CHECK(address(b) % 64 == 0);
  CHECK(address(floats.data()) % alignof(float) == 0);
  CHECK(address(b) >= address(a) + 10);
  CHECK(address(floats.data()) >= address(b) + 100);

  const auto regions = pools.regions();
  REQUIRE(regions.size() == 3);
  CHECK(std::strcmp(regions[1].name, "b") == 0);
  CHECK(regions[1].size_bytes == 100);
  CHECK(regions[1].offset_bytes == address(b) - address(memory));
  CHECK(regions[2].size_bytes == 7 * sizeof(float));
}

TEST_CASE("after seal every carve is refused and counted, and the map is unchanged") {
  alignas(64) std::byte memory[1024];
  MemoryPools pools(memory, sizeof(memory));
  REQUIRE(pools.carve("before", 64) != nullptr);
  pools.seal();
  CHECK(pools.sealed());
  CHECK(pools.carve("after", 64) == nullptr);
  CHECK(pools.carve_array<int>("after_array", 4).empty());
  CHECK(pools.refused_after_seal() == 2);
  CHECK(pools.refused_out_of_room() == 0);
  CHECK(pools.regions().size() == 1);
  CHECK(pools.refused_total() == 2);
}

TEST_CASE("malformed carve requests are refused and counted") {
  alignas(64) std::byte memory[256];
  MemoryPools pools(memory, sizeof(memory));
  CHECK(pools.carve(nullptr, 8) == nullptr);
  CHECK(pools.carve("zero", 0) == nullptr);
  CHECK(pools.carve("odd_align", 8, 3) == nullptr);
  CHECK(pools.refused_bad_request() == 3);
  CHECK(pools.used_bytes() == 0);
}

TEST_CASE("the memory map has room for cap::kMaxMemoryRegions regions; one more is refused without using memory") {
  alignas(64) std::byte memory[4096];
  MemoryPools pools(memory, sizeof(memory));
  for (int i = 0; i < loom::cap::kMaxMemoryRegions; ++i) REQUIRE(pools.carve("r", 1, 1) != nullptr);
  const std::size_t used = pools.used_bytes();
  CHECK(pools.carve("one_too_many", 1, 1) == nullptr);
  CHECK(pools.refused_map_full() == 1);
  CHECK(pools.used_bytes() == used);
}

TEST_CASE("the memory map lists every region, the total and the refusals") {
  alignas(64) std::byte memory[2048];
  MemoryPools pools(memory, sizeof(memory));
  REQUIRE(pools.carve("keypoints", 300) != nullptr);
  REQUIRE(pools.carve("descriptors", 500) != nullptr);
  pools.seal();
  CHECK(pools.carve("late", 8) == nullptr);

  std::FILE* file = std::tmpfile();
  REQUIRE(file != nullptr);
  REQUIRE(pools.print_memory_map(file));
  std::rewind(file);
  char text[1024] = {};
  const std::size_t n = std::fread(text, 1, sizeof(text) - 1, file);
  std::fclose(file);
  REQUIRE(n > 0);
  CHECK(std::strstr(text, "keypoints") != nullptr);
  CHECK(std::strstr(text, "descriptors") != nullptr);
  char totals[128];
  std::snprintf(totals, sizeof(totals), "2 regions, %zu of %zu bytes used, sealed", pools.used_bytes(),
                pools.size_bytes());
  CHECK(std::strstr(text, totals) != nullptr);
  CHECK(std::strstr(text, "1 after seal") != nullptr);
}

TEST_CASE("start-up memory is one aligned region the pools can carve") {
  const std::size_t size_bytes = FramePool::required_bytes(64, 48);
  loom::fw::StartupMemory memory(size_bytes);
  REQUIRE(memory.ok());
  CHECK(memory.size_bytes() == size_bytes);
  CHECK(address(memory.data()) % loom::fw::kRegionAlign_bytes == 0);
  MemoryPools pools(memory);
  FramePool frames;
  CHECK(frames.init(pools, 64, 48));  // required_bytes() is enough, alignment included
}

TEST_CASE("frame slots: acquire until exhausted, the refusal counted, release makes a slot free again") {
  const int width_px = 33;  // not a multiple of the alignment: slots still start aligned
  const int height_px = 20;
  alignas(64) std::byte memory[FramePool::required_bytes(width_px, height_px)];
  MemoryPools pools(memory, sizeof(memory));
  FramePool frames;
  REQUIRE(frames.init(pools, width_px, height_px));
  CHECK(frames.available() == FramePool::kSlots);

  loom::MutableGreyImage slots[FramePool::kSlots];
  for (auto& s : slots) {
    s = frames.acquire();
    REQUIRE(s.data != nullptr);
    CHECK(s.width_px == width_px);
    CHECK(s.height_px == height_px);
    CHECK(s.stride_bytes == width_px);
    CHECK(address(s.data) % loom::fw::kRegionAlign_bytes == 0);
    std::memset(s.data, 0xAB, static_cast<std::size_t>(width_px) * height_px);  // ASan: the whole slot is ours
  }
  CHECK(frames.in_use() == FramePool::kSlots);

  const auto refused = frames.acquire();
  CHECK(refused.data == nullptr);
  CHECK(frames.exhausted_count() == 1);

  CHECK(frames.release(slots[1].data));
  CHECK(frames.available() == 1);
  const auto again = frames.acquire();
  CHECK(again.data == slots[1].data);
  CHECK(frames.high_water() == FramePool::kSlots);
}

TEST_CASE("frame slots: releasing a foreign pointer, a slot twice, or an interior pointer is refused and counted") {
  alignas(64) std::byte memory[FramePool::required_bytes(16, 16)];
  MemoryPools pools(memory, sizeof(memory));
  FramePool frames;
  REQUIRE(frames.init(pools, 16, 16));
  const auto slot = frames.acquire();
  REQUIRE(slot.data != nullptr);
  std::uint8_t foreign[16];
  CHECK_FALSE(frames.release(foreign));
  CHECK_FALSE(frames.release(slot.data + 1));
  CHECK_FALSE(frames.release(nullptr));
  CHECK(frames.release(slot.data));
  CHECK_FALSE(frames.release(slot.data));
  CHECK(frames.bad_release_count() == 4);
  CHECK(frames.in_use() == 0);
}

TEST_CASE("frame pool init refuses bad sizes, a second init, and a region that does not fit") {
  alignas(64) std::byte memory[FramePool::required_bytes(16, 16)];
  MemoryPools pools(memory, sizeof(memory));
  FramePool frames;
  CHECK_FALSE(frames.init(pools, 0, 16));
  CHECK_FALSE(frames.init(pools, loom::cap::kMaxImageWidth_px + 1, 16));
  CHECK_FALSE(frames.init(pools, 32, 32));  // larger than the region
  CHECK(pools.refused_out_of_room() == 1);
  CHECK(frames.acquire().data == nullptr);  // not initialised: nothing to give, counted
  CHECK(frames.exhausted_count() == 1);
  REQUIRE(frames.init(pools, 16, 16));
  CHECK_FALSE(frames.init(pools, 16, 16));
}
