// cv::Mat buffers from the sealed pool: creation, sharing, copying, release,
// and the counted fall-back to OpenCV's allocator when the pool cannot serve.
#include <doctest/doctest.h>

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "firmware/memory_pools.hpp"
#include "firmware/pool_mat_allocator.hpp"

namespace {

using loom::fw::PoolMatAllocator;

// A pool carved from its own start-up region, as the firmware does it.
struct PoolFixture {
  loom::fw::StartupMemory memory{PoolMatAllocator::required_bytes()};
  loom::fw::MemoryPools pools{memory};
  PoolMatAllocator allocator;
  PoolFixture() {
    REQUIRE(memory.ok());
    REQUIRE(allocator.init(pools));
    pools.seal();
  }
};

// Rows x cols of CV_32FC1 that fill at most one block.
constexpr int kCols = 256;
constexpr int kRowsPerBlock = static_cast<int>(PoolMatAllocator::kBlockBytes / (kCols * sizeof(float)));

cv::Mat pooled(PoolMatAllocator& allocator, int rows, int cols, int type) {
  cv::Mat m;
  m.allocator = &allocator;
  m.create(rows, cols, type);
  return m;
}

}  // namespace

TEST_CASE("a matrix created with the pool allocator lives in a pool block with OpenCV's layout") {
  PoolFixture f;
  cv::Mat m = pooled(f.allocator, 100, 75, CV_8UC3);
  REQUIRE(m.u != nullptr);
  CHECK(m.u->currAllocator == &f.allocator);
  CHECK(f.allocator.owns_data(m.data));
  CHECK(m.datastart == m.u->origdata);
  CHECK(reinterpret_cast<std::uintptr_t>(m.data) % loom::fw::kRegionAlign_bytes == 0);
  // Steps and size as StdMatAllocator gives them: continuous rows.
  CHECK(m.step[1] == m.elemSize());
  CHECK(m.step[0] == static_cast<std::size_t>(m.cols) * m.elemSize());
  CHECK(m.isContinuous());
  CHECK(m.u->size == m.total() * m.elemSize());
  CHECK(m.u->refcount == 1);
  CHECK((m.u->flags & cv::UMatData::USER_ALLOCATED) == 0);
  m.setTo(cv::Scalar(1, 2, 3));
  CHECK(m.at<cv::Vec3b>(99, 74) == cv::Vec3b(1, 2, 3));

  const auto s = f.allocator.stats();
  CHECK(s.blocks_in_use == 1);
  CHECK(s.pool_allocations == 1);
  CHECK(s.fallback_total() == 0);
}

TEST_CASE("copies share the block through the reference count; it returns to the pool with the last copy") {
  PoolFixture f;
  cv::Mat a = pooled(f.allocator, kRowsPerBlock, kCols, CV_32FC1);
  a.setTo(cv::Scalar(7.0));
  {
    cv::Mat b = a;                          // shares
    cv::Mat roi = a(cv::Rect(10, 10, 20, 20));  // shares too
    CHECK(a.u->refcount == 3);
    CHECK(b.data == a.data);
    CHECK(f.allocator.stats().blocks_in_use == 1);
    a.release();
    CHECK(f.allocator.stats().blocks_in_use == 1);  // b and roi still hold it
    CHECK(b.at<float>(5, 5) == 7.0f);
    CHECK(roi.at<float>(0, 0) == 7.0f);
    CHECK(b.u->refcount == 2);
  }
  CHECK(f.allocator.stats().blocks_in_use == 0);
}

TEST_CASE("copyTo into a pooled destination takes a second block and copies the pixels") {
  PoolFixture f;
  cv::Mat src = pooled(f.allocator, 40, 30, CV_16SC2);
  cv::randu(src, cv::Scalar(-100, -100), cv::Scalar(100, 100));
  cv::Mat dst;
  dst.allocator = &f.allocator;
  src.copyTo(dst);
  CHECK(dst.data != src.data);
  CHECK(f.allocator.owns_data(dst.data));
  CHECK(cv::norm(src, dst, cv::NORM_INF) == 0.0);
  CHECK(f.allocator.stats().blocks_in_use == 2);

  // clone() builds a fresh Mat with no allocator set: OpenCV's default, not ours.
  cv::Mat copy = src.clone();
  CHECK_FALSE(f.allocator.owns_data(copy.data));
  CHECK(f.allocator.stats().blocks_in_use == 2);
}

TEST_CASE("re-creating a pooled matrix with another size gives its old block back") {
  PoolFixture f;
  cv::Mat m = pooled(f.allocator, 10, 10, CV_8UC1);
  m.create(20, 20, CV_8UC1);
  CHECK(f.allocator.owns_data(m.data));
  m.create(20, 20, CV_8UC1);  // same size: OpenCV keeps the buffer
  const auto s = f.allocator.stats();
  CHECK(s.blocks_in_use == 1);
  CHECK(s.pool_allocations == 2);
  m.release();
  CHECK(f.allocator.stats().blocks_in_use == 0);
}

TEST_CASE("an n-dimensional matrix gets the same step layout as from OpenCV's own allocator") {
  PoolFixture f;
  const int sizes[] = {4, 5, 6};
  cv::Mat ours;
  ours.allocator = &f.allocator;
  ours.create(3, sizes, CV_32FC2);
  cv::Mat theirs(3, sizes, CV_32FC2);
  REQUIRE(f.allocator.owns_data(ours.data));
  for (int i = 0; i < 3; ++i) CHECK(ours.step[i] == theirs.step[i]);
  CHECK(ours.u->size == theirs.u->size);
}

TEST_CASE("a request larger than a block falls back to OpenCV's allocator, counted, and works") {
  PoolFixture f;
  cv::Mat big = pooled(f.allocator, kRowsPerBlock + 1, kCols, CV_32FC1);
  REQUIRE(!big.empty());
  CHECK_FALSE(f.allocator.owns_data(big.data));
  CHECK(big.u->currAllocator != &f.allocator);
  big.setTo(cv::Scalar(3.0));
  CHECK(big.at<float>(kRowsPerBlock, kCols - 1) == 3.0f);
  const auto s = f.allocator.stats();
  CHECK(s.fallback_too_large == 1);
  CHECK(s.fallback_exhausted == 0);
  CHECK(s.blocks_in_use == 0);
  big.release();  // freed by OpenCV's allocator, never seen by ours
  CHECK(f.allocator.stats().foreign_deallocations == 0);
}

TEST_CASE("when every block is out the next matrix falls back, counted; a released block serves again") {
  PoolFixture f;
  std::vector<cv::Mat> held;  // test-side storage, not the firmware's
  for (std::size_t i = 0; i < PoolMatAllocator::kBlocks; ++i) held.push_back(pooled(f.allocator, 8, 8, CV_8UC1));
  for (const auto& m : held) CHECK(f.allocator.owns_data(m.data));
  CHECK(f.allocator.stats().blocks_in_use == PoolMatAllocator::kBlocks);

  cv::Mat extra = pooled(f.allocator, 8, 8, CV_8UC1);
  CHECK(!extra.empty());
  CHECK_FALSE(f.allocator.owns_data(extra.data));
  CHECK(f.allocator.stats().fallback_exhausted == 1);

  held[3].release();
  cv::Mat again = pooled(f.allocator, 8, 8, CV_8UC1);
  CHECK(f.allocator.owns_data(again.data));
  CHECK(f.allocator.stats().blocks_high_water == PoolMatAllocator::kBlocks);
}

TEST_CASE("before init every request falls back, counted") {
  PoolMatAllocator allocator;
  CHECK_FALSE(allocator.initialised());
  cv::Mat m = pooled(allocator, 4, 4, CV_8UC1);
  CHECK(!m.empty());
  CHECK(allocator.stats().fallback_exhausted == 1);
}

TEST_CASE("init carves one named region and is refused after seal") {
  loom::fw::StartupMemory memory{PoolMatAllocator::required_bytes()};
  REQUIRE(memory.ok());
  loom::fw::MemoryPools pools{memory};
  pools.seal();
  PoolMatAllocator late;
  CHECK_FALSE(late.init(pools));
  CHECK(pools.refused_after_seal() == 1);

  loom::fw::MemoryPools fresh{memory};
  PoolMatAllocator allocator;
  REQUIRE(allocator.init(fresh));
  CHECK_FALSE(allocator.init(fresh));  // once only
  REQUIRE(fresh.regions().size() == 1);
  CHECK(fresh.regions()[0].size_bytes == PoolMatAllocator::kBlocks * PoolMatAllocator::kBlockBytes);
}

TEST_CASE("a header with caller-owned data uses a pool header but no block, and never frees the data") {
  PoolFixture f;
  alignas(16) std::uint8_t user_data[64] = {};
  const int sizes[] = {8, 8};
  std::size_t steps[2] = {PoolMatAllocator::kAutoStep, PoolMatAllocator::kAutoStep};
  cv::UMatData* u = f.allocator.allocate(2, sizes, CV_8UC1, user_data, steps, cv::ACCESS_RW, cv::USAGE_DEFAULT);
  REQUIRE(u != nullptr);
  CHECK(u->data == user_data);
  CHECK((u->flags & cv::UMatData::USER_ALLOCATED) != 0);
  CHECK(steps[1] == 1);
  CHECK(steps[0] == 8);
  CHECK(f.allocator.stats().blocks_in_use == 0);
  f.allocator.deallocate(u);
  CHECK(f.allocator.stats().foreign_deallocations == 0);
}

TEST_CASE("as the process-wide default allocator the pool falls back to OpenCV's own, not to itself") {
  PoolFixture f;
  cv::MatAllocator* previous = cv::Mat::getDefaultAllocator();
  cv::Mat::setDefaultAllocator(&f.allocator);
  {
    cv::Mat in_pool(8, 8, CV_8UC1);  // no allocator set: the default, now the pool
    CHECK(f.allocator.owns_data(in_pool.data));
    cv::Mat too_big(kRowsPerBlock + 1, kCols, CV_32FC1);
    CHECK(!too_big.empty());
    CHECK_FALSE(f.allocator.owns_data(too_big.data));
    CHECK(f.allocator.stats().fallback_too_large == 1);
  }
  cv::Mat::setDefaultAllocator(previous);
  CHECK(f.allocator.stats().blocks_in_use == 0);
}
