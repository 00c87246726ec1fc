// An OpenCV matrix allocator over fixed blocks carved from the memory pools,
// so the detector's cv::Mat buffers come from the sealed region and not from
// the heap.
//
// cap::kMatPoolBlocks blocks of cap::kMatPoolBlockBytes each; the UMatData
// headers OpenCV needs are placement-new'ed into a fixed ObjectPool. The
// data layout, steps and reference counting follow OpenCV 4.6's
// StdMatAllocator (modules/core/src/matrix.cpp) exactly; only where the
// bytes come from differs.
//
// Safe reaction to out-of-room: a request larger than a block, or made when
// every block (or header) is out, or before init(), is counted and handed to
// OpenCV's default allocator, so OpenCV never fails. The fallback counters
// are the visible event (a heap allocation in the frame path); the memory
// tests expect them to stay at zero in steady state.
//
// Usage: `cv::Mat m; m.allocator = &pool; m.create(rows, cols, type);`
// The allocator must outlive every matrix it allocated.
#pragma once
#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <mutex>

#include "firmware/capacities.hpp"
#include "core/object_pool.hpp"
#include "firmware/memory_pools.hpp"

namespace loom::fw {

class PoolMatAllocator final : public cv::MatAllocator {
 public:
  static constexpr std::size_t kBlocks = static_cast<std::size_t>(cap::kMatPoolBlocks);
  static constexpr std::size_t kBlockBytes = cap::kMatPoolBlockBytes;
  static_assert(kBlockBytes % kRegionAlign_bytes == 0, "every block must start aligned");

  // "No step given" for caller-owned data: CV_AUTOSTEP of OpenCV's C API
  // (opencv2/core/core_c.h), which StdMatAllocator tests; spelled here to
  // keep the legacy C header out.
  static constexpr std::size_t kAutoStep = 0x7fffffff;

  // What init() will carve, alignment included; for sizing StartupMemory.
  static constexpr std::size_t required_bytes() { return kBlocks * kBlockBytes + kRegionAlign_bytes; }

  PoolMatAllocator() = default;
  PoolMatAllocator(const PoolMatAllocator&) = delete;
  PoolMatAllocator& operator=(const PoolMatAllocator&) = delete;
  ~PoolMatAllocator() override = default;

  // Carves the region "mat_blocks". False when already done or refused.
  bool init(MemoryPools& pools);
  bool initialised() const;

  // cv::MatAllocator.
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data, std::size_t* step,
                         cv::AccessFlag flags, cv::UMatUsageFlags usage_flags) const override;
  bool allocate(cv::UMatData* data, cv::AccessFlag access_flags, cv::UMatUsageFlags usage_flags) const override;
  void deallocate(cv::UMatData* data) const override;

  struct Stats {
    std::size_t blocks_in_use = 0;
    std::size_t blocks_high_water = 0;
    std::uint32_t pool_allocations = 0;
    std::uint32_t fallback_too_large = 0;     // request > kBlockBytes
    std::uint32_t fallback_exhausted = 0;     // no block or header free, or before init()
    std::uint32_t foreign_deallocations = 0;  // a header not ours (a bug elsewhere); left alone
    std::uint32_t fallback_total() const { return fallback_too_large + fallback_exhausted; }
  };
  // A consistent snapshot of the counters (all since construction).
  Stats stats() const;

  // True when `p` points into one of the blocks.
  bool owns_data(const void* p) const;

 private:
  cv::UMatData* fall_back(int dims, const int* sizes, int type, void* data, std::size_t* step, cv::AccessFlag flags,
                          cv::UMatUsageFlags usage_flags) const;
  int block_index(const void* p) const;

  // OpenCV's interface makes allocate/deallocate const; the pool's state is
  // the allocator's private business, hence mutable, and guarded because
  // OpenCV may release a matrix from one of its worker threads.
  mutable std::mutex mutex_;
  std::uint8_t* blocks_ = nullptr;  // written once by init(), before any matrix exists
  mutable SlotTable<kBlocks> block_slots_;
  mutable ObjectPool<cv::UMatData, kBlocks> headers_;
  mutable Stats counts_;  // blocks_in_use / blocks_high_water are filled in by stats()
};

}  // namespace loom::fw
