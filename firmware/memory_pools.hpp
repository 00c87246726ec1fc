// The firmware's single memory region and what start-up carves from it
// (F Prime's allocate-once rule, its BufferManager's fixed bins).
//
// Start-up obtains one region (StartupMemory: one heap call, or a static
// array), carves named regions from it with carve() — frame slots, OpenCV
// matrix blocks, whatever the detector asks for — prints the memory map and
// seals. After seal() every carve is refused and counted, so "no allocation
// after initialisation" is a property the tests can check. Running out is
// never a crash: carve() returns null, FramePool::acquire() returns an empty
// image, and each refusal is a counter in the map.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "core/byte_arena.hpp"
#include "firmware/capacities.hpp"
#include "core/fixed_vector.hpp"
#include "core/image_view.hpp"
#include "core/span.hpp"
#include "firmware/text_out.hpp"

namespace loom::fw {

// Cache line, and OpenCV's own allocation alignment (CV_MALLOC_ALIGN): frame
// rows and matrix blocks start on it so vectorised code gets what it expects.
inline constexpr std::size_t kRegionAlign_bytes = 64;

constexpr std::size_t round_up_to_align(std::size_t bytes) {
  return (bytes + kRegionAlign_bytes - 1) / kRegionAlign_bytes * kRegionAlign_bytes;
}

// The one start-up allocation, held until the owner is destroyed (at exit).
// ok() is false when the system refused it; start-up must then stop.
class StartupMemory {
 public:
  explicit StartupMemory(std::size_t size_bytes);
  ~StartupMemory();
  StartupMemory(const StartupMemory&) = delete;
  StartupMemory& operator=(const StartupMemory&) = delete;

  bool ok() const { return memory_ != nullptr; }
  std::byte* data() const { return memory_; }
  std::size_t size_bytes() const { return memory_ != nullptr ? size_bytes_ : 0; }

 private:
  std::byte* memory_ = nullptr;
  std::size_t size_bytes_ = 0;
};

// One row of the memory map.
struct MemoryRegion {
  const char* name = nullptr;    // static string from the caller
  std::size_t offset_bytes = 0;  // from the start of the region, after alignment
  std::size_t size_bytes = 0;
};

class MemoryPools {
 public:
  MemoryPools(std::byte* memory, std::size_t size_bytes) : base_(memory), arena_(memory, size_bytes) {}
  explicit MemoryPools(const StartupMemory& memory) : MemoryPools(memory.data(), memory.size_bytes()) {}
  MemoryPools(const MemoryPools&) = delete;
  MemoryPools& operator=(const MemoryPools&) = delete;

  // A named region of `bytes` aligned to `align` (a power of two). Null, and
  // counted, when sealed, out of room, the map is full (cap::kMaxMemoryRegions)
  // or the request is malformed (null name, zero bytes, bad alignment).
  // `name` must outlive the pools (a string literal).
  void* carve(const char* name, std::size_t bytes, std::size_t align = alignof(std::max_align_t));
  template <typename T>
  Span<T> carve_array(const char* name, std::size_t count) {
    void* p = carve(name, sizeof(T) * count, alignof(T));
    return p != nullptr ? Span<T>(static_cast<T*>(p), count) : Span<T>();
  }

  void seal() { arena_.seal(); }
  bool sealed() const { return arena_.sealed(); }

  Span<const MemoryRegion> regions() const { return regions_.span(); }
  std::size_t used_bytes() const { return arena_.used_bytes(); }  // includes alignment padding
  std::size_t size_bytes() const { return arena_.size_bytes(); }

  std::uint32_t refused_after_seal() const { return arena_.refused_after_seal(); }
  std::uint32_t refused_out_of_room() const { return arena_.refused_out_of_room(); }
  std::uint32_t refused_map_full() const { return refused_map_full_; }
  std::uint32_t refused_bad_request() const { return refused_bad_request_; }
  std::uint32_t refused_total() const {
    return refused_after_seal() + refused_out_of_room() + refused_map_full_ + refused_bad_request_;
  }

  // Every region with its offset and size, the total, and the refusals.
  void write_memory_map(TextOut& out) const;
  bool print_memory_map(std::FILE* file) const;

 private:
  const std::byte* base_;
  ByteArena arena_;
  FixedVector<MemoryRegion, cap::kMaxMemoryRegions> regions_;
  std::uint32_t refused_map_full_ = 0;
  std::uint32_t refused_bad_request_ = 0;
};

// In-use flags for N slots whose storage lives elsewhere (frame buffers,
// matrix blocks): lowest free index first, exhaustion counted.
template <std::size_t N>
class SlotTable {
  static_assert(N > 0, "a pool with no slots is a bug");

 public:
  // The slot's index, or -1 when every slot is out (counted).
  int acquire() {
    for (std::size_t i = 0; i < N; ++i) {
      if (!in_use_[i]) {
        in_use_[i] = true;
        ++used_;
        if (used_ > high_water_) high_water_ = used_;
        return static_cast<int>(i);
      }
    }
    ++exhausted_count_;
    return -1;
  }
  // False, changing nothing, for an index out of range or not out.
  bool release(int i) {
    if (i < 0 || static_cast<std::size_t>(i) >= N || !in_use_[i]) return false;
    in_use_[i] = false;
    --used_;
    return true;
  }
  std::size_t used() const { return used_; }
  std::size_t high_water() const { return high_water_; }
  std::uint32_t exhausted_count() const { return exhausted_count_; }

 private:
  bool in_use_[N] = {};
  std::size_t used_ = 0;
  std::size_t high_water_ = 0;
  std::uint32_t exhausted_count_ = 0;
};

// cap::kFramePoolSlots grey frame buffers of the configured size, carved as
// one region "frame_slots". A camera writes into an acquired slot; the
// pipeline releases it when done.
class FramePool {
 public:
  static constexpr std::size_t kSlots = static_cast<std::size_t>(cap::kFramePoolSlots);

  // What init() will carve, alignment included; for sizing StartupMemory.
  static constexpr std::size_t required_bytes(int width_px, int height_px) {
    return kSlots * round_up_to_align(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px)) +
           kRegionAlign_bytes;
  }

  FramePool() = default;
  FramePool(const FramePool&) = delete;
  FramePool& operator=(const FramePool&) = delete;

  // False when the size is outside (0, cap::kMaxImage*_px], init() was already
  // done, or the pools refused the region.
  bool init(MemoryPools& pools, int width_px, int height_px);
  bool initialised() const { return slots_base_ != nullptr; }

  // A free slot (stride = width), or an image with data == nullptr when all
  // are out or before init() (counted in exhausted_count()).
  MutableGreyImage acquire();
  // False, and counted, for a pointer that is not a slot of this pool or not out.
  bool release(const std::uint8_t* slot_data);

  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  std::size_t in_use() const { return slots_.used(); }
  std::size_t available() const { return initialised() ? kSlots - slots_.used() : 0; }
  std::size_t high_water() const { return slots_.high_water(); }
  std::uint32_t exhausted_count() const { return slots_.exhausted_count() + acquired_before_init_; }
  std::uint32_t bad_release_count() const { return bad_release_count_; }

 private:
  std::uint8_t* slots_base_ = nullptr;
  std::size_t slot_stride_bytes_ = 0;  // distance between slots (aligned)
  int width_px_ = 0;
  int height_px_ = 0;
  SlotTable<kSlots> slots_;
  std::uint32_t acquired_before_init_ = 0;
  std::uint32_t bad_release_count_ = 0;
};

}  // namespace loom::fw
