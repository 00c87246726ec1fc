#include "firmware/memory_pools.hpp"

#include <new>

namespace loom::fw {

namespace {

bool is_power_of_two(std::size_t x) { return x != 0 && (x & (x - 1)) == 0; }

}  // namespace

StartupMemory::StartupMemory(std::size_t size_bytes) : size_bytes_(size_bytes) {
  // The firmware's one heap call; nothrow so a refusal is an answer
  // start-up can report rather than an exception.
  if (size_bytes_ > 0)
    memory_ = static_cast<std::byte*>(::operator new(size_bytes_, std::align_val_t(kRegionAlign_bytes), std::nothrow));
}

StartupMemory::~StartupMemory() {
  if (memory_ != nullptr) ::operator delete(memory_, std::align_val_t(kRegionAlign_bytes));
}

void* MemoryPools::carve(const char* name, std::size_t bytes, std::size_t align) {
  if (name == nullptr || bytes == 0 || !is_power_of_two(align)) {
    ++refused_bad_request_;
    return nullptr;
  }
  // A sealed arena counts its own refusal; check the map only before that.
  if (!arena_.sealed() && regions_.full()) {
    ++refused_map_full_;
    return nullptr;
  }
  void* p = arena_.allocate(bytes, align);
  if (p == nullptr) return nullptr;
  const auto offset = static_cast<std::size_t>(static_cast<const std::byte*>(p) - base_);
  regions_.push_back(MemoryRegion{name, offset, bytes});
  return p;
}

void MemoryPools::write_memory_map(TextOut& out) const {
  out.print("memory map: %zu regions, %zu of %zu bytes used%s\n", regions_.size(), used_bytes(), size_bytes(),
            sealed() ? ", sealed" : "");
  out.print("  %10s %10s  %s\n", "offset", "bytes", "name");
  for (const MemoryRegion& r : regions_) out.print("  %10zu %10zu  %s\n", r.offset_bytes, r.size_bytes, r.name);
  out.print("  refused: %u after seal, %u out of room, %u map full, %u bad request\n", refused_after_seal(),
            refused_out_of_room(), refused_map_full_, refused_bad_request_);
}

bool MemoryPools::print_memory_map(std::FILE* file) const {
  TextOut out(file);
  write_memory_map(out);
  return !out.truncated();
}

bool FramePool::init(MemoryPools& pools, int width_px, int height_px) {
  if (initialised()) return false;
  if (width_px <= 0 || height_px <= 0 || width_px > cap::kMaxImageWidth_px || height_px > cap::kMaxImageHeight_px)
    return false;
  const std::size_t stride_bytes =
      round_up_to_align(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px));
  void* p = pools.carve("frame_slots", kSlots * stride_bytes, kRegionAlign_bytes);
  if (p == nullptr) return false;
  slots_base_ = static_cast<std::uint8_t*>(p);
  slot_stride_bytes_ = stride_bytes;
  width_px_ = width_px;
  height_px_ = height_px;
  return true;
}

MutableGreyImage FramePool::acquire() {
  if (!initialised()) {
    ++acquired_before_init_;
    return MutableGreyImage{};
  }
  const int i = slots_.acquire();
  if (i < 0) return MutableGreyImage{};
  return MutableGreyImage{slots_base_ + static_cast<std::size_t>(i) * slot_stride_bytes_, width_px_, height_px_,
                          width_px_};
}

bool FramePool::release(const std::uint8_t* slot_data) {
  // Compare addresses as integers: the pointer may belong to any object.
  const auto p = reinterpret_cast<std::uintptr_t>(slot_data);
  const auto base = reinterpret_cast<std::uintptr_t>(slots_base_);
  const bool inside = initialised() && p >= base && p < base + kSlots * slot_stride_bytes_ &&
                      (p - base) % slot_stride_bytes_ == 0;
  if (!inside || !slots_.release(static_cast<int>((p - base) / slot_stride_bytes_))) {
    ++bad_release_count_;
    return false;
  }
  return true;
}

}  // namespace loom::fw
