// Vulkan device memory on its own, no mesh: what creating and freeing a mesh buffer (VkBufferBox) costs per size,
// and how fast a pass streams and gathers through buffers below and above 4 GiB, at offsets below and above
// 4 GiB, and whether a pass's stores land where they belong (a wrapped address is as fast as a right one). Issue
// 17: on an H100, Vulkan's buffer growth cost 20x CUDA's for the same buffers, and the refinement passes went wrong
// once a mesh buffer passed 4 GiB (docs/BENCHMARKS.md, runs 15 and 21). GDMR_VK_ALLOCATION=shared
// allocates as gdmr did before run 13, without dedicated allocations (src/engine/backends/vulkan/vk_buffer.cpp).
//
//   bench_vk_memory [LARGEST_GIB (default 6)]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "backends/vulkan/vk_buffer.h"
#include "backends/vulkan/vk_context.h"
#include "backends/vulkan/vk_pipeline.h"
#include "gdmr_shaders.h"

using namespace gdmr;

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

// Push constants of shaders/bench_memory.comp.
struct MemoryPush {
  uint64_t src, dst, first;
  uint32_t count, mode;
};
static_assert(sizeof(MemoryPush) == 32);

void time_allocations(VkContext& ctx, double largest_gib) {
  for (double gib : {0.25, 1.0, 2.0, 4.0, 6.0}) {
    if (gib > largest_gib) break;
    const auto bytes = static_cast<VkDeviceSize>(gib * kGiB);
    double alloc = 1e30, release = 1e30;
    for (int rep = 0; rep < 3; ++rep) {
      auto t0 = Clock::now();
      VkBufferBox b(ctx, bytes, "bench");
      alloc = std::min(alloc, ms_since(t0));
      t0 = Clock::now();
      b = VkBufferBox();
      release = std::min(release, ms_since(t0));
    }
    std::printf("allocate %.2f GiB: %.2f ms (%.1f GB/s), free: %.2f ms (%.1f GB/s)\n", gib, alloc,
                bytes / 1e6 / alloc, release, bytes / 1e6 / release);
  }
}

// One pass of `count` words at word offset `first` of buffers `src` and `dst`; best of three, in ms.
double time_pass(VkContext& ctx, const ComputePipeline& pipe, const VkBufferBox& src, const VkBufferBox& dst,
                 uint64_t first, uint32_t count, uint32_t mode) {
  const MemoryPush push{src.device_address(), dst.device_address(), first, count, mode};
  const uint32_t groups = (count + pipe.local_size_x() - 1) / pipe.local_size_x(), gx = std::min<uint32_t>(groups, 65535), gy = (groups + gx - 1) / gx;
  double best = 1e30;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = Clock::now();
    ctx.submit_and_wait([&](VkCommandBuffer cmd) {
      pipe.push(cmd, push);
      pipe.dispatch(cmd, gx, gy);
    });
    best = std::min(best, ms_since(t0));
  }
  return best;
}

// Where the pass's stores went (runs 15 and 21: `ref.v[i]` past 4 GiB wrapped on NVIDIA, at full speed, and the
// timings alone never showed it): the range's first and last elements must hold 2 (src + 1; for records, their
// new_triangles word), the buffer having been zeroed before the pass.
std::string check_stores(const VkBufferBox& dst, uint64_t first, uint32_t n, bool records) {
  const uint64_t stride = records ? 56 : 4, field = records ? 52 : 0;
  std::string out;
  for (const uint64_t i : {first, first + n - 1}) {
    uint32_t v = 0;
    dst.download_bytes(&v, 4, i * stride + field);
    if (v != 2u)
      out += "; WRONG: element " + std::to_string(i) + " (byte " + std::to_string(i * stride + field) + ") holds " +
             std::to_string(v) + ", not 2 (the stores went elsewhere: a wrapped address?)";
  }
  return out.empty() ? "; stores where they belong" : out;
}

void time_access(VkContext& ctx, double largest_gib) {
  const ComputePipeline pipe(ctx, shader_spirv("bench_memory"), sizeof(MemoryPush), "bench_memory");
  const double small_gib = std::min(1.0, largest_gib / 4);
  const auto words = static_cast<uint32_t>(small_gib * kGiB / 4);  // each pass: this many words read + written
  for (double gib : {small_gib, largest_gib}) {
    const auto bytes = static_cast<VkDeviceSize>(gib * kGiB);
    VkBufferBox src(ctx, bytes, "src"), dst(ctx, bytes, "dst");
    src.fill(1);
    dst.fill(0);
    const uint64_t total_words = bytes / 4;
    std::vector<uint64_t> offsets{0};
    if (total_words >= 2 * uint64_t(words)) offsets.push_back(total_words - words);  // the buffer's far end
    for (uint64_t first : offsets)
      for (uint32_t mode : {0u, 1u, 2u, 3u, 6u, 7u, 14u, 15u, 18u, 19u}) {
        if ((mode & 2u) && first + words > UINT32_MAX) continue;  // a 32-bit index cannot reach it
        // Records (bit 4): the same bytes as `words` words, as 56-byte records from the same byte offset.
        const bool records = mode & 16u;
        const uint64_t at = records ? first * 4 / 56 : first;
        const uint32_t n = records ? static_cast<uint32_t>(uint64_t(words) * 4 / 56) : words;
        const bool stores = (mode & 4u) == 0u;  // a plain store of src + 1 (= 2) to every element of the range
        if (stores) dst.fill(0);
        const double ms = time_pass(ctx, pipe, src, dst, at, n, mode);
        const char* op = records ? "56-byte records" : (mode & 8u) ? "64-bit atomicMax" : (mode & 4u) ? "32-bit atomicAdd" : "load + store";
        std::printf("buffers of %.2f GiB, %u words at %.2f GiB, %s, %s address, %s: %.3f ms (%.0f GB/s)%s\n", gib,
                    words, first * 4 / kGiB, (mode & 1) ? "gather" : "stream", (mode & 2) ? "32-bit index" : "64-bit",
                    op, ms, 2.0 * words * 4 / 1e6 / ms, stores ? check_stores(dst, at, n, records).c_str() : "");
      }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const double largest = argc > 1 ? std::atof(argv[1]) : 6.0;
  try {
    std::unique_ptr<VkContext> ctx = VkContext::create();
    const char* knobs = std::getenv("GDMR_VK_ALLOCATION");
    std::printf("device: %s; GDMR_VK_ALLOCATION=%s\n", ctx->device_name().c_str(), knobs ? knobs : "");
    time_allocations(*ctx, largest);
    time_access(*ctx, largest);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_vk_memory: %s\n", e.what());
    return 1;
  }
  return 0;
}
