// Fixed pool of N objects with an O(1) free list (ETL's pool, F Prime's
// buffer manager): acquire() returns nullptr when every slot is out, and
// the refusal is counted; it never falls back to the heap.
#pragma once
#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>

namespace loom {

template <typename T, std::size_t N>
class ObjectPool {
  static_assert(N > 0 && N < 65535, "pool size");

 public:
  ObjectPool() {
    for (std::size_t i = 0; i < N; ++i) next_free_[i] = static_cast<std::uint16_t>(i + 1);
  }
  ObjectPool(const ObjectPool&) = delete;
  ObjectPool& operator=(const ObjectPool&) = delete;
  ~ObjectPool() {
    for (std::size_t i = 0; i < N; ++i)
      if (in_use_[i]) slot(i)->~T();
  }

  template <typename... Args>
  T* acquire(Args&&... args) {
    if (free_head_ == N) {
      ++exhausted_count_;
      return nullptr;
    }
    const std::size_t i = free_head_;
    free_head_ = next_free_[i];
    in_use_[i] = true;
    ++used_;
    if (used_ > high_water_) high_water_ = used_;
    return new (&storage_[i]) T(static_cast<Args&&>(args)...);
  }

  // Returns false (and changes nothing) for a pointer that is not ours or not out.
  bool release(T* p) {
    if (p == nullptr) return false;
    const auto* base = reinterpret_cast<const unsigned char*>(&storage_[0]);
    const auto* q = reinterpret_cast<const unsigned char*>(p);
    if (q < base || q >= base + sizeof(storage_)) return false;
    const std::size_t offset = static_cast<std::size_t>(q - base);
    if (offset % sizeof(Slot) != 0) return false;
    const std::size_t i = offset / sizeof(Slot);
    if (!in_use_[i]) return false;
    p->~T();
    in_use_[i] = false;
    next_free_[i] = static_cast<std::uint16_t>(free_head_);
    free_head_ = i;
    --used_;
    return true;
  }

  std::size_t used() const { return used_; }
  std::size_t available() const { return N - used_; }
  std::size_t high_water() const { return high_water_; }
  static constexpr std::size_t capacity() { return N; }
  std::uint32_t exhausted_count() const { return exhausted_count_; }

 private:
  using Slot = typename std::aligned_storage<sizeof(T), alignof(T)>::type;
  T* slot(std::size_t i) { return std::launder(reinterpret_cast<T*>(&storage_[i])); }

  Slot storage_[N];
  std::uint16_t next_free_[N];
  bool in_use_[N] = {};
  std::size_t free_head_ = 0;
  std::size_t used_ = 0;
  std::size_t high_water_ = 0;
  std::uint32_t exhausted_count_ = 0;
};

}  // namespace loom
