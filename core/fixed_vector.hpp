// Fixed-capacity vector: the capacity is in the type, the storage is inline,
// and running out of room is an answer the caller sees (push_back returns
// false and the overflow is counted), never a hidden allocation.
// In the manner of ETL's vector<T, N>; T must be trivially destructible so
// that clear() is O(1) and the type can live in static storage.
#pragma once
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "core/span.hpp"

namespace loom {

template <typename T, std::size_t Capacity>
class FixedVector {
  static_assert(std::is_trivially_destructible<T>::value, "FixedVector holds plain data");
  static_assert(Capacity > 0, "a zero-capacity vector is a bug");

 public:
  static constexpr std::size_t kCapacity = Capacity;

  bool push_back(const T& value) {
    if (size_ == Capacity) {
      ++overflow_count_;
      return false;
    }
    items_[size_++] = value;
    return true;
  }
  void pop_back() {
    if (size_ > 0) --size_;
  }
  void clear() { size_ = 0; }
  // Shrinks or grows within capacity; growing value-initialises nothing (plain data).
  bool resize(std::size_t n) {
    if (n > Capacity) {
      ++overflow_count_;
      return false;
    }
    size_ = n;
    return true;
  }

  std::size_t size() const { return size_; }
  static constexpr std::size_t capacity() { return Capacity; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == Capacity; }
  // How many insertions were refused since construction (an out-of-room event).
  std::uint32_t overflow_count() const { return overflow_count_; }

  T& operator[](std::size_t i) { return items_[i]; }
  const T& operator[](std::size_t i) const { return items_[i]; }
  T& back() { return items_[size_ - 1]; }
  const T& back() const { return items_[size_ - 1]; }
  T* data() { return items_; }
  const T* data() const { return items_; }
  T* begin() { return items_; }
  T* end() { return items_ + size_; }
  const T* begin() const { return items_; }
  const T* end() const { return items_ + size_; }
  Span<T> span() { return Span<T>(items_, size_); }
  Span<const T> span() const { return Span<const T>(items_, size_); }

 private:
  T items_[Capacity]{};
  std::size_t size_ = 0;
  std::uint32_t overflow_count_ = 0;
};

}  // namespace loom
