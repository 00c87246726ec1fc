#include "firmware/pool_mat_allocator.hpp"

namespace loom::fw {

bool PoolMatAllocator::init(MemoryPools& pools) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (blocks_ != nullptr) return false;
  void* p = pools.carve("mat_blocks", kBlocks * kBlockBytes, kRegionAlign_bytes);
  if (p == nullptr) return false;
  blocks_ = static_cast<std::uint8_t*>(p);
  return true;
}

bool PoolMatAllocator::initialised() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return blocks_ != nullptr;
}

cv::UMatData* PoolMatAllocator::allocate(int dims, const int* sizes, int type, void* data0, std::size_t* step,
                                         cv::AccessFlag flags, cv::UMatUsageFlags usage_flags) const {
  // Total bytes and steps as StdMatAllocator computes them: innermost
  // dimension first; a caller's own data keeps the caller's steps.
  std::size_t total = CV_ELEM_SIZE(type);
  for (int i = dims - 1; i >= 0; --i) {
    if (step != nullptr) {
      if (data0 != nullptr && step[i] != kAutoStep) {
        CV_Assert(total <= step[i]);
        total = step[i];
      } else {
        step[i] = total;
      }
    }
    total *= static_cast<std::size_t>(sizes[i]);
  }

  std::unique_lock<std::mutex> lock(mutex_);
  // A caller's own data needs only a header; everything else needs a block.
  if (data0 == nullptr && total > kBlockBytes) {
    ++counts_.fallback_too_large;
    lock.unlock();
    return fall_back(dims, sizes, type, data0, step, flags, usage_flags);
  }
  const int block = (data0 == nullptr && blocks_ != nullptr) ? block_slots_.acquire() : -1;
  cv::UMatData* u = nullptr;
  if (data0 != nullptr || block >= 0) u = headers_.acquire(static_cast<const cv::MatAllocator*>(this));
  if (u == nullptr) {
    block_slots_.release(block);
    ++counts_.fallback_exhausted;
    lock.unlock();
    return fall_back(dims, sizes, type, data0, step, flags, usage_flags);
  }
  ++counts_.pool_allocations;
  // UMatData's constructor set currAllocator = prevAllocator = this and zero
  // refcounts; cv::Mat adds the first reference after we return.
  u->data = u->origdata =
      data0 != nullptr ? static_cast<uchar*>(data0) : blocks_ + static_cast<std::size_t>(block) * kBlockBytes;
  u->size = total;
  if (data0 != nullptr) u->flags |= cv::UMatData::USER_ALLOCATED;
  return u;
}

bool PoolMatAllocator::allocate(cv::UMatData* u, cv::AccessFlag, cv::UMatUsageFlags) const {
  // Host memory is always there; as StdMatAllocator, only a null is refused.
  return u != nullptr;
}

void PoolMatAllocator::deallocate(cv::UMatData* u) const {
  if (u == nullptr) return;
  CV_Assert(u->urefcount == 0);
  CV_Assert(u->refcount == 0);
  const bool user_allocated = (u->flags & cv::UMatData::USER_ALLOCATED) != 0;

  std::lock_guard<std::mutex> lock(mutex_);
  const int block = block_index(u->origdata);
  // Runs ~UMatData; refuses a header that is not from our storage.
  if (!headers_.release(u)) {
    ++counts_.foreign_deallocations;
    return;
  }
  if (!user_allocated) block_slots_.release(block);
}

cv::UMatData* PoolMatAllocator::fall_back(int dims, const int* sizes, int type, void* data0, std::size_t* step,
                                          cv::AccessFlag flags, cv::UMatUsageFlags usage_flags) const {
  // The returned header names the default allocator as its owner, so the
  // matrix is later freed there and never comes back through deallocate().
  // If this pool was made the process default, use OpenCV's own allocator
  // rather than recurse.
  const cv::MatAllocator* fallback = cv::Mat::getDefaultAllocator();
  if (fallback == this) fallback = cv::Mat::getStdAllocator();
  return fallback->allocate(dims, sizes, type, data0, step, flags, usage_flags);
}

int PoolMatAllocator::block_index(const void* p) const {
  if (!owns_data(p)) return -1;
  const auto offset = reinterpret_cast<std::uintptr_t>(p) - reinterpret_cast<std::uintptr_t>(blocks_);
  return offset % kBlockBytes == 0 ? static_cast<int>(offset / kBlockBytes) : -1;
}

bool PoolMatAllocator::owns_data(const void* p) const {
  if (blocks_ == nullptr || p == nullptr) return false;
  const auto q = reinterpret_cast<std::uintptr_t>(p);
  const auto base = reinterpret_cast<std::uintptr_t>(blocks_);
  return q >= base && q < base + kBlocks * kBlockBytes;
}

PoolMatAllocator::Stats PoolMatAllocator::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stats s = counts_;
  s.blocks_in_use = block_slots_.used();
  s.blocks_high_water = block_slots_.high_water();
  return s;
}

}  // namespace loom::fw
