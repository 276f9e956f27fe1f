// The Vulkan backend's buffer growth (backends/vulkan/vk_buffer_set.h): kept buffers keep their contents and are
// copied one at a time (the peak holds one old block, not all of them), new space is zero, scratch shrinks, and
// the --gpu-memory budget stops a growth before it allocates, leaving the buffer as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "backends/vulkan/vk_buffer_set.h"
#include "core/error.h"
#include "vk_test_support.h"

namespace gdmr {
namespace {

constexpr VkDeviceSize kMiB = VkDeviceSize(1) << 20;

#define GDMR_NEED_VULKAN_CONTEXT(ctx)                 \
  std::string why_;                                   \
  VkContext* ctx = shared_context(why_);              \
  if (!ctx) GTEST_SKIP() << "no Vulkan device: " << why_

std::vector<uint32_t> pattern(size_t n, uint32_t seed) {
  std::vector<uint32_t> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = seed * 2654435761u + uint32_t(i);
  return v;
}

TEST(VkBufferSet, KeptBuffersGrowOneAtATimeKeepingTheirContents) {
  GDMR_NEED_VULKAN_CONTEXT(ctx);
  VkBufferSet set;
  set.reset(*ctx, 0, 0);
  set.create(0, kMiB, "a");
  set.create(1, kMiB, "b");
  const auto a = pattern(kMiB / 4, 1), b = pattern(kMiB / 4, 2);
  set[0].upload(std::span<const uint32_t>(a));
  set[1].upload(std::span<const uint32_t>(b));
  EXPECT_EQ(set.peak_bytes(), 2 * kMiB);

  EXPECT_TRUE(set.ensure(0, 4 * kMiB, true, true));
  EXPECT_EQ(set[0].size(), 4 * kMiB);  // exact: no 1.5x step
  EXPECT_TRUE(set.ensure(1, 4 * kMiB, true, true));
  // While b was copied: a's new block, b's old and new blocks (a's old block was already freed).
  EXPECT_EQ(set.peak_bytes(), 9 * kMiB);
  EXPECT_EQ(set.bytes(), 8 * kMiB);
  EXPECT_FALSE(set.flush());  // kept growth is flushed at once: nothing pending

  for (uint32_t k = 0; k < 2; ++k) {
    std::vector<uint32_t> got(4 * kMiB / 4);
    set[k].download(std::span<uint32_t>(got));
    const auto& want = k == 0 ? a : b;
    EXPECT_TRUE(std::equal(want.begin(), want.end(), got.begin())) << "buffer " << k << " lost its contents";
    EXPECT_TRUE(std::all_of(got.begin() + want.size(), got.end(), [](uint32_t x) { return x == 0; }))
        << "buffer " << k << ": the grown part is not zero";
  }
  // Not exact: at least 1.5x.
  EXPECT_TRUE(set.ensure(0, 4 * kMiB + 16, true));
  EXPECT_EQ(set[0].size(), 6 * kMiB);
  EXPECT_FALSE(set.ensure(0, 5 * kMiB, true));  // big enough already
}

TEST(VkBufferSet, ScratchGrowthIsBatchedAndShrinksZeroFilled) {
  GDMR_NEED_VULKAN_CONTEXT(ctx);
  VkBufferSet set;
  set.reset(*ctx, 0, 0);
  set.create(0, kMiB, "pool");
  const auto p = pattern(kMiB / 4, 3);
  set[0].upload(std::span<const uint32_t>(p));
  EXPECT_TRUE(set.ensure(0, 8 * kMiB, false, true));
  EXPECT_EQ(set.peak_bytes(), 8 * kMiB);  // scratch: the old block was freed before the new one came
  EXPECT_TRUE(set.flush());               // the zero fill was pending
  EXPECT_FALSE(set.shrink_scratch(0, 4 * kMiB));  // not more than twice that
  EXPECT_TRUE(set.shrink_scratch(0, 2 * kMiB));
  EXPECT_EQ(set[0].size(), 2 * kMiB);
  set.flush();
  std::vector<uint32_t> got(2 * kMiB / 4, 1);
  set[0].download(std::span<uint32_t>(got));
  EXPECT_TRUE(std::all_of(got.begin(), got.end(), [](uint32_t x) { return x == 0; }));
}

TEST(VkBufferSet, TheBudgetStopsAGrowthBeforeItAllocates) {
  GDMR_NEED_VULKAN_CONTEXT(ctx);
  VkBufferSet set;
  set.reset(*ctx, 3 * kMiB, 0);
  set.create(0, kMiB, "tri_v");
  const auto a = pattern(kMiB / 4, 4);
  set[0].upload(std::span<const uint32_t>(a));
  try {
    set.ensure(0, 4 * kMiB, true, true);
    FAIL() << "a growth past the budget went through";
  } catch (const LimitError& e) {
    EXPECT_NE(std::string(e.what()).find("growing tri_v"), std::string::npos) << e.what();
  }
  EXPECT_EQ(set[0].size(), kMiB);
  std::vector<uint32_t> got(kMiB / 4);
  set[0].download(std::span<uint32_t>(got));
  EXPECT_EQ(got, a);
  EXPECT_THROW(set.create(1, 3 * kMiB, "more"), LimitError);
}

}  // namespace
}  // namespace gdmr
