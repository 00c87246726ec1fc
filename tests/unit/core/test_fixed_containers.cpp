// The fixed-capacity containers report running out of room; none of them
// falls back to the heap or loses what it already holds.
#include <doctest/doctest.h>

#include <cstdint>

#include "core/byte_arena.hpp"
#include "core/fixed_vector.hpp"
#include "core/object_pool.hpp"

namespace {

std::uintptr_t address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

// Counts live objects so the pool's construction and destruction are visible.
struct Tracked {
  static int live;
  int value;
  explicit Tracked(int v) : value(v) { ++live; }
  ~Tracked() { --live; }
};
int Tracked::live = 0;

}  // namespace

TEST_CASE("FixedVector refuses a push past capacity, counts it and keeps its contents") {
  loom::FixedVector<int, 4> v;
  for (int i = 0; i < 4; ++i) CHECK(v.push_back(10 * i));
  CHECK(v.full());
  CHECK_FALSE(v.push_back(99));
  CHECK_FALSE(v.push_back(98));
  CHECK(v.overflow_count() == 2);
  REQUIRE(v.size() == v.capacity());
  for (int i = 0; i < 4; ++i) CHECK(v[static_cast<std::size_t>(i)] == 10 * i);
  CHECK(v.back() == 30);
}

TEST_CASE("FixedVector resize beyond capacity is refused and counted; within capacity it works") {
  loom::FixedVector<int, 4> v;
  CHECK(v.push_back(1));
  CHECK_FALSE(v.resize(5));
  CHECK(v.size() == 1);
  CHECK(v.overflow_count() == 1);
  CHECK(v.resize(3));
  CHECK(v.size() == 3);
  v.pop_back();
  CHECK(v.size() == 2);
  v.clear();
  CHECK(v.empty());
  CHECK(v.push_back(5));  // clear makes room again; the count of past refusals stays
  CHECK(v.overflow_count() == 1);
  CHECK(v.span().size() == 1);
}

TEST_CASE("ObjectPool returns null when every slot is out, counts it, and reuses a released slot") {
  Tracked::live = 0;
  {
    loom::ObjectPool<Tracked, 3> pool;
    Tracked* a = pool.acquire(1);
    Tracked* b = pool.acquire(2);
    Tracked* c = pool.acquire(3);
    REQUIRE(a != nullptr);
    REQUIRE(b != nullptr);
    REQUIRE(c != nullptr);
    CHECK(Tracked::live == 3);
    CHECK(pool.available() == 0);
    CHECK(pool.acquire(4) == nullptr);
    CHECK(pool.exhausted_count() == 1);
    CHECK(Tracked::live == 3);  // the refused one was never built

    CHECK(pool.release(b));
    CHECK(Tracked::live == 2);
    Tracked* d = pool.acquire(5);
    CHECK(d == b);  // same slot
    CHECK(d->value == 5);
    CHECK(a->value == 1);
    CHECK(c->value == 3);
    CHECK(pool.high_water() == 3);
  }
  CHECK(Tracked::live == 0);  // the pool destroys what is still out
}

TEST_CASE("ObjectPool refuses to release a foreign pointer, a misaligned one, or a slot twice") {
  Tracked::live = 0;
  loom::ObjectPool<Tracked, 2> pool;
  Tracked* a = pool.acquire(1);
  REQUIRE(a != nullptr);
  Tracked outsider(2);
  CHECK_FALSE(pool.release(&outsider));
  CHECK_FALSE(pool.release(nullptr));
  // One byte into a slot: inside the storage but not a slot start (made
  // through an integer: a byte-pointer cast would raise the alignment, which
  // -Wcast-align refuses on armhf).
  auto* inside = reinterpret_cast<Tracked*>(reinterpret_cast<std::uintptr_t>(a) + 1);
  CHECK_FALSE(pool.release(inside));
  CHECK(pool.used() == 1);
  CHECK(pool.release(a));
  CHECK_FALSE(pool.release(a));
  CHECK(pool.used() == 0);
  CHECK(Tracked::live == 1);  // only the outsider
}

TEST_CASE("ByteArena aligns each request and refuses one that does not fit, counting it") {
  alignas(64) std::byte memory[256];
  loom::ByteArena arena(memory, sizeof(memory));
  void* a = arena.allocate(3, 1);
  void* b = arena.allocate(8, 32);
  REQUIRE(a != nullptr);
  REQUIRE(b != nullptr);
  CHECK(address(b) % 32 == 0);
  CHECK(address(b) >= address(a) + 3);
  auto doubles = arena.allocate_array<double>(4);
  REQUIRE(doubles.size() == 4);
  CHECK(address(doubles.data()) % alignof(double) == 0);

  const std::size_t used = arena.used_bytes();
  CHECK(arena.allocate(arena.size_bytes() - used + 1, 1) == nullptr);
  CHECK(arena.refused_out_of_room() == 1);
  CHECK(arena.used_bytes() == used);  // a refusal takes nothing
  CHECK(arena.allocate(arena.size_bytes() - used, 1) != nullptr);
  CHECK(arena.allocate(1, 1) == nullptr);
  CHECK(arena.refused_out_of_room() == 2);
}

TEST_CASE("ByteArena padding counts against the room: an aligned request that fits only unaligned is refused") {
  alignas(64) std::byte memory[64];
  loom::ByteArena arena(memory, sizeof(memory));
  REQUIRE(arena.allocate(1, 1) != nullptr);
  CHECK(arena.allocate(40, 32) == nullptr);  // 31 bytes of padding + 40 > 63 left
  CHECK(arena.refused_out_of_room() == 1);
  CHECK(arena.allocate(40, 1) != nullptr);
}

TEST_CASE("ByteArena refuses every request after seal and counts them apart from out-of-room") {
  alignas(64) std::byte memory[128];
  loom::ByteArena arena(memory, sizeof(memory));
  REQUIRE(arena.allocate(16) != nullptr);
  arena.seal();
  CHECK(arena.sealed());
  CHECK(arena.allocate(16) == nullptr);
  CHECK(arena.allocate_array<int>(2).empty());
  CHECK(arena.refused_after_seal() == 2);
  CHECK(arena.refused_out_of_room() == 0);
  CHECK(arena.used_bytes() == 16);
}

TEST_CASE("a ByteArena over no memory refuses everything") {
  loom::ByteArena arena;
  CHECK(arena.allocate(1, 1) == nullptr);
  CHECK(arena.refused_out_of_room() == 1);
}
