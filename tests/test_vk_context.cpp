// The Vulkan compute foundation: context creation and device reporting, buffer transfers (chunked through the
// staging buffer), grow(), addressing past one binding's range through device addresses, the shader registry,
// timestamps and the error paths. Skips when no Vulkan device with shaderFloat64 exists.
#include <gtest/gtest.h>

#if GDMR_HAVE_VULKAN
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "backends/vulkan/vk_buffer.h"
#include "backends/vulkan/vk_check.h"
#include "backends/vulkan/vk_context.h"
#include "backends/vulkan/vk_pipeline.h"
#include "core/pslg.h"
#include "gdmr_shaders.h"
#include "vk_test_support.h"

namespace gdmr {
namespace {


#define GDMR_NEED_VULKAN(ctx)                                                                       \
  std::string why_;                                                                                 \
  VkContext* ctx = shared_context(why_);                                                            \
  if (!ctx) GTEST_SKIP() << "no Vulkan device with shaderFloat64/shaderInt64/bufferDeviceAddress: " \
                         << why_

// Push constants of shaders/test_predicates.comp.
struct PredicatePush {
  uint64_t points, results, consts;
  uint32_t points_first, results_first, count, pad;
};
static_assert(sizeof(PredicatePush) == 40);

TEST(VkContext, CreatesAndDescribesDevice) {
  GDMR_NEED_VULKAN(ctx);
  std::printf("  device: %s (%s), subgroup %u, validation %s\n", ctx->device_name().c_str(),
              device_type_name(ctx->properties().deviceType), ctx->subgroup_size(),
              ctx->validation_enabled() ? "on" : "off");
  EXPECT_FALSE(ctx->device_name().empty());
  EXPECT_GE(ctx->limits().maxPushConstantsSize, 128u);
  EXPECT_GT(ctx->subgroup_size(), 0u);
  EXPECT_GT(ctx->device_local_bytes(), 0u);
  const std::vector<VkDeviceInfo> devices = VkContext::list_devices();
  ASSERT_FALSE(devices.empty());
  bool found = false;
  for (const VkDeviceInfo& d : devices) found |= d.suitable && d.name == ctx->device_name();
  EXPECT_TRUE(found) << "the chosen device is not among list_devices()' suitable ones";
}

TEST(VkContext, BadDeviceIndexListsDevices) {
  GDMR_NEED_VULKAN(ctx);
  VkContextOptions opt;
  opt.device_index = 999;
  try {
    VkContext::create(opt);
    FAIL() << "device 999 accepted";
  } catch (const VulkanError& e) {
    EXPECT_NE(std::string(e.what()).find("devices seen"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(ctx->device_name()), std::string::npos) << e.what();
  }
}

TEST(VkCheck, NamesCallAndResultAndTypesDeviceLoss) {
  try {
    GDMR_VK_CHECK(VK_ERROR_DEVICE_LOST);
    FAIL();
  } catch (const DeviceLostError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("VK_ERROR_DEVICE_LOST"), std::string::npos) << m;
    EXPECT_NE(m.find("device lost"), std::string::npos) << m;
    EXPECT_EQ(e.result(), VK_ERROR_DEVICE_LOST);
  }
  try {
    GDMR_VK_CHECK(VK_ERROR_OUT_OF_POOL_MEMORY);
    FAIL();
  } catch (const DeviceLostError&) {
    FAIL() << "not a device loss";
  } catch (const VulkanError& e) {
    EXPECT_NE(std::string(e.what()).find("VK_ERROR_OUT_OF_POOL_MEMORY"), std::string::npos) << e.what();
  }
}

TEST(VkShaders, RegistryHasEveryModule) {
  bool found = false;
  for (std::string_view n : shader_names()) {
    const std::span<const uint32_t> code = shader_spirv(n);
    ASSERT_GE(code.size(), 5u) << n;
    EXPECT_EQ(code[0], 0x07230203u) << n;  // SPIR-V magic
    found |= n == "test_predicates";
  }
  EXPECT_TRUE(found);
  EXPECT_THROW(shader_spirv("no_such_shader"), std::invalid_argument);
}

TEST(VkBuffer, UploadDownloadRoundTripChunked) {
  GDMR_NEED_VULKAN(ctx);
  // Larger than the staging buffer (1 MiB here) so the transfer is split into chunks; an odd word count
  // checks the last partial chunk.
  ctx->set_staging_bytes(1u << 20);
  const size_t n = (3u << 20) / 4 + 3;
  std::vector<uint32_t> data(n);
  std::mt19937 rng(7);
  for (uint32_t& v : data) v = rng();
  VkBufferBox buf(*ctx, n * 4, "roundtrip");
  EXPECT_GE(buf.size(), n * 4);
  EXPECT_NE(buf.device_address(), 0u);
  buf.upload(data);
  std::vector<uint32_t> back(n);
  buf.download(back);
  EXPECT_TRUE(back == data);

  // Partial transfers at an offset.
  const std::vector<uint32_t> patch = {1, 2, 3, 4, 5};
  buf.upload(patch, 4 * 1001);
  std::vector<uint32_t> window(7);
  buf.download(window, 4 * 1000);
  EXPECT_EQ(window, (std::vector<uint32_t>{data[1000], 1, 2, 3, 4, 5, data[1006]}));
  EXPECT_THROW(buf.upload(patch, buf.size() - 8), std::out_of_range);
  ctx->set_staging_bytes(StagingBuffer::kDefaultBytes);
  EXPECT_EQ(ctx->validation_errors(), 0u);
}

TEST(VkBuffer, GrowPreservesContentsAndZeroesTail) {
  GDMR_NEED_VULKAN(ctx);
  std::vector<uint32_t> data(1000);
  std::iota(data.begin(), data.end(), 17u);
  VkBufferBox buf(*ctx, data.size() * 4, "growing");
  buf.upload(data);
  const VkDeviceAddress before = buf.device_address();
  buf.grow(5000 * 4);
  EXPECT_GE(buf.size(), 5000u * 4);
  EXPECT_NE(buf.device_address(), before);
  std::vector<uint32_t> back(5000);
  buf.download(back);
  EXPECT_TRUE(std::equal(data.begin(), data.end(), back.begin()));
  EXPECT_TRUE(std::all_of(back.begin() + 1000, back.end(), [](uint32_t v) { return v == 0; }));
  buf.grow(16);  // smaller: no-op
  EXPECT_GE(buf.size(), 5000u * 4);
  buf.fill(0xA5A5A5A5u);
  buf.download(back);
  EXPECT_TRUE(std::all_of(back.begin(), back.end(), [](uint32_t v) { return v == 0xA5A5A5A5u; }));
}

TEST(VkBuffer, OutOfMemoryIsAClearError) {
  GDMR_NEED_VULKAN(ctx);
  try {
    VkBufferBox huge(*ctx, VkDeviceSize(1) << 44, "the huge test array");  // 16 TiB
    FAIL() << "16 TiB allocation succeeded";
  } catch (const GpuMemoryError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("GPU memory exhausted allocating 16777216 MiB for the huge test array"), std::string::npos) << m;
  }
}

// A 160 MiB buffer, more than one storage binding may cover on lavapipe (128 MiB): the harness reads its points
// at 140 MiB and writes its result into the last word, all through the buffer's device address.
TEST(VkBuffer, BeyondBindingRangeThroughDeviceAddress) {
  GDMR_NEED_VULKAN(ctx);
  const VkDeviceSize bytes = VkDeviceSize(160) << 20;
  std::unique_ptr<VkBufferBox> buf;
  try {
    buf = std::make_unique<VkBufferBox>(*ctx, bytes, "big");
  } catch (const GpuMemoryError& e) {
    GTEST_SKIP() << e.what();
  }
  if (ctx->limits().maxStorageBufferRange >= bytes)
    std::printf("note: %s binds up to %u bytes, so 160 MiB is within one binding's range here\n",
                ctx->device_name().c_str(), ctx->limits().maxStorageBufferRange);
  const VkDeviceSize points_at = VkDeviceSize(140) << 20;  // 64 bytes per case
  const std::vector<Vec2> pts = {{0, 0}, {1, 0}, {0, 1}, {0.1, 0.1}};
  buf->upload(pts, points_at);
  const std::vector<uint32_t> sentinel = {0xDEADBEEFu, 0xFFFFFFFFu};
  buf->upload(sentinel, bytes - 8);

  ComputePipeline pipe(*ctx, shader_spirv("test_predicates"), sizeof(PredicatePush), "test_predicates");
  PredicatePush pc{};
  pc.points = buf->device_address();
  pc.results = buf->device_address();
  pc.points_first = static_cast<uint32_t>(points_at / 64);
  pc.results_first = static_cast<uint32_t>(bytes / 4 - 1);
  pc.count = 1;
  ctx->submit_and_wait([&](VkCommandBuffer cmd) {
    pipe.push(cmd, pc);
    pipe.dispatch(cmd, 1);
  });
  std::vector<uint32_t> back(2);
  buf->download(back, bytes - 8);
  EXPECT_EQ(back[0], 0xDEADBEEFu) << "the word before the result was overwritten";
  // orient +1 and incircle +1 (d inside), both certified by the filter: (1+1) | (1+1) << 2.
  EXPECT_EQ(back[1], 2u | (2u << 2)) << std::hex << back[1];
  EXPECT_EQ(ctx->validation_errors(), 0u);
}

TEST(VkProfiler, TimestampsAreNonNegative) {
  GDMR_NEED_VULKAN(ctx);
  Profiler prof(*ctx);
  if (!prof.supported()) GTEST_SKIP() << ctx->device_name() << " has no timestamps on its compute queue";

  const uint32_t n = 4096;
  std::vector<Vec2> pts(4 * n);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (Vec2& p : pts) p = {u(rng), u(rng)};
  VkBufferBox points(*ctx, pts.size() * sizeof(Vec2), "points");
  VkBufferBox results(*ctx, n * 4, "results");
  points.upload(pts);
  ComputePipeline pipe(*ctx, shader_spirv("test_predicates"), sizeof(PredicatePush), "test_predicates");
  EXPECT_EQ(pipe.local_size_x(), 64u);
  PredicatePush pc{points.device_address(), results.device_address(), 0, 0, 0, n, 0};

  CommandBuffer cb(*ctx);
  VkCommandBuffer cmd = cb.begin();
  prof.reset(cmd);
  for (int rep = 0; rep < 2; ++rep) {
    prof.begin(cmd, "predicates");
    pipe.push(cmd, pc);
    pipe.dispatch(cmd, pipe.groups_for(n));
    compute_barrier(cmd);
    prof.end(cmd, "predicates");
  }
  prof.begin(cmd, "empty");
  prof.end(cmd, "empty");
  cb.end();
  cb.submit_and_wait();

  const std::vector<Profiler::Entry> r = prof.results();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].name, "predicates");
  EXPECT_EQ(r[0].count, 2u);
  EXPECT_EQ(r[1].name, "empty");
  EXPECT_EQ(r[1].count, 1u);
  for (const Profiler::Entry& e : r) EXPECT_GE(e.ms, 0.0) << e.name;

  // The recording can be submitted again without re-recording.
  results.fill(0xFFFFFFFFu);  // never a harness answer (its top byte is always 0)
  cb.submit_and_wait();
  std::vector<uint32_t> out(n);
  results.download(out);
  EXPECT_TRUE(std::none_of(out.begin(), out.end(), [](uint32_t v) { return v == 0xFFFFFFFFu; }));
  EXPECT_EQ(ctx->validation_errors(), 0u);
}

}  // namespace
}  // namespace gdmr

#else
TEST(VkContext, NotBuilt) { GTEST_SKIP() << "built without the Vulkan backend (GDMR_WITH_VULKAN=OFF)"; }
#endif
