// A linear arena over memory someone else owns: start-up code carves every
// runtime buffer out of it, then seals it. After seal() every request is
// refused and counted, so "no allocation after initialisation" is a checked
// property rather than a convention (F Prime's allocate-once rule).
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/span.hpp"

namespace loom {

class ByteArena {
 public:
  ByteArena() = default;
  ByteArena(std::byte* memory, std::size_t size_bytes) : base_(memory), size_bytes_(size_bytes) {}

  // Null when sealed or out of room (both counted). align must be a power of two.
  void* allocate(std::size_t bytes, std::size_t align = alignof(std::max_align_t)) {
    if (sealed_) {
      ++refused_after_seal_;
      return nullptr;
    }
    const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(base_) + used_bytes_;
    const std::uintptr_t aligned = (start + (align - 1)) & ~std::uintptr_t(align - 1);
    const std::size_t padding = static_cast<std::size_t>(aligned - start);
    if (base_ == nullptr || padding + bytes > size_bytes_ - used_bytes_) {
      ++refused_out_of_room_;
      return nullptr;
    }
    used_bytes_ += padding + bytes;
    return reinterpret_cast<void*>(aligned);
  }

  template <typename T>
  Span<T> allocate_array(std::size_t count) {
    void* p = allocate(sizeof(T) * count, alignof(T));
    return p ? Span<T>(static_cast<T*>(p), count) : Span<T>();
  }

  void seal() { sealed_ = true; }
  bool sealed() const { return sealed_; }
  std::size_t used_bytes() const { return used_bytes_; }
  std::size_t size_bytes() const { return size_bytes_; }
  std::uint32_t refused_after_seal() const { return refused_after_seal_; }
  std::uint32_t refused_out_of_room() const { return refused_out_of_room_; }

 private:
  std::byte* base_ = nullptr;
  std::size_t size_bytes_ = 0;
  std::size_t used_bytes_ = 0;
  bool sealed_ = false;
  std::uint32_t refused_after_seal_ = 0;
  std::uint32_t refused_out_of_room_ = 0;
};

}  // namespace loom
