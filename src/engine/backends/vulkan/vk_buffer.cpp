#include "backends/vulkan/vk_buffer.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <stdexcept>
#include <utility>

#include "backends/vulkan/vk_check.h"
#include "backends/vulkan/vk_context.h"
#include "backends/vulkan/vk_pipeline.h"

namespace gdmr {
namespace {

std::string mib(VkDeviceSize bytes) {
  const double m = static_cast<double>(bytes) / (1024.0 * 1024.0);
  char buf[32];
  std::snprintf(buf, sizeof buf, m >= 10 ? "%.0f" : "%.1f", m);
  return buf;
}

[[noreturn]] void out_of_memory(VkResult r, VkDeviceSize bytes, const std::string& name, const std::string& why = {}) {
  throw GpuMemoryError("GPU memory exhausted allocating " + mib(bytes) + " MiB for " + name + " (" +
                       vk_result_name(r) + (why.empty() ? "" : ", " + why) + ")");
}

struct Allocation {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  uint32_t type = 0;
};

// One buffer with its own dedicated allocation. A handful of big mesh arrays is the whole workload, far below
// maxMemoryAllocationCount, so no sub-allocator.
// Memory type choice: the first of `wants` that some allowed type satisfies (each a required set of flags,
// tried with `preferred` first).
struct MemoryWant {
  VkMemoryPropertyFlags required, preferred;
};

// Every buffer gets its own VkDeviceMemory with VkMemoryDedicatedAllocateInfo naming it. On NVIDIA's driver that
// made creating and freeing a buffer 30x cheaper (1 GiB: 0.5 ms against 16 ms each way, bench_vk_memory on an
// H200) and took Vulkan's buffer growth at 109M triangles from 1.33 s to 0.12 s (docs/BENCHMARKS.md, run 13).
// GDMR_VK_ALLOCATION=shared allocates without it, for bench_vk_memory's comparison. Read once.
bool dedicated_allocations() {
  static const bool dedicated = [] {
    const char* e = std::getenv("GDMR_VK_ALLOCATION");
    return !(e && std::string(e) == "shared");
  }();
  return dedicated;
}

Allocation allocate(VkContext& ctx, VkDeviceSize bytes, VkBufferUsageFlags usage, std::initializer_list<MemoryWant> wants,
                    bool device_address, const std::string& name) {
  // maxMemoryAllocationSize is where an allocation *may* start to fail (the spec lets a driver return
  // VK_ERROR_OUT_OF_DEVICE_MEMORY above it, not more): NVIDIA reports 4 GiB, which a 67M-triangle mesh's
  // candidate pool passed (H100 run 5), while its heap is 80 GB. So a larger allocation is tried, and a refusal
  // names the limit.
  const bool over_limit = ctx.max_allocation_bytes() && bytes > ctx.max_allocation_bytes();
  const std::string limit = over_limit ? "above the device's advertised largest allocation of " +
                                             mib(ctx.max_allocation_bytes()) + " MiB" : "";
  Allocation a;
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = bytes;
  bci.usage = usage;
  bci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkResult r = vkCreateBuffer(ctx.device(), &bci, nullptr, &a.buffer);
  if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY) out_of_memory(r, bytes, name, limit);
  GDMR_VK_CHECK(r);

  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(ctx.device(), a.buffer, &req);
  a.type = UINT32_MAX;
  for (const MemoryWant& w : wants)
    if (a.type == UINT32_MAX) a.type = ctx.find_memory_type(req.memoryTypeBits, w.required, w.preferred);
  if (a.type == UINT32_MAX) {
    vkDestroyBuffer(ctx.device(), a.buffer, nullptr);
    throw VulkanError("no memory type fits buffer " + name);
  }
  VkMemoryAllocateFlagsInfo flags{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO};
  flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
  VkMemoryDedicatedAllocateInfo dedicated_info{VK_STRUCTURE_TYPE_MEMORY_DEDICATED_ALLOCATE_INFO};
  dedicated_info.buffer = a.buffer;
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  mai.pNext = device_address ? &flags : nullptr;
  if (dedicated_allocations()) {
    dedicated_info.pNext = mai.pNext;
    mai.pNext = &dedicated_info;
  }
  mai.allocationSize = req.size;
  mai.memoryTypeIndex = a.type;
  r = vkAllocateMemory(ctx.device(), &mai, nullptr, &a.memory);
  if (r != VK_SUCCESS) {
    vkDestroyBuffer(ctx.device(), a.buffer, nullptr);
    if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY) out_of_memory(r, bytes, name, limit);
    GDMR_VK_CHECK(r);
  }
  r = vkBindBufferMemory(ctx.device(), a.buffer, a.memory, 0);
  if (r != VK_SUCCESS) {
    vkDestroyBuffer(ctx.device(), a.buffer, nullptr);
    vkFreeMemory(ctx.device(), a.memory, nullptr);
    GDMR_VK_CHECK(r);
  }
  return a;
}

void require_valid(const VkBufferBox& b, const char* what) {
  if (!b.valid()) throw std::logic_error(std::string(what) + " on an empty VkBufferBox");
}

constexpr VkDeviceSize round16(VkDeviceSize n) { return std::max<VkDeviceSize>(16, (n + 15) & ~VkDeviceSize(15)); }

}  // namespace

// ---- StagingBuffer ----

StagingBuffer::StagingBuffer(VkContext& ctx, VkDeviceSize bytes) : ctx_(ctx), size_(round16(bytes)) {
  // Cached memory makes downloads fast on discrete GPUs; coherent saves the flush/invalidate calls.
  const VkMemoryPropertyFlags host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
  const VkMemoryPropertyFlags coherent = host | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  Allocation a = allocate(ctx, size_, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                          {{coherent, VK_MEMORY_PROPERTY_HOST_CACHED_BIT}, {host, VK_MEMORY_PROPERTY_HOST_CACHED_BIT}},
                          false, "the staging buffer");
  buffer_ = a.buffer;
  memory_ = a.memory;
  coherent_ = ctx.memory_properties().memoryTypes[a.type].propertyFlags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  const VkResult r = vkMapMemory(ctx.device(), memory_, 0, VK_WHOLE_SIZE, 0, &mapped_);
  if (r != VK_SUCCESS) {
    vkDestroyBuffer(ctx.device(), buffer_, nullptr);
    vkFreeMemory(ctx.device(), memory_, nullptr);
    GDMR_VK_CHECK(r);
  }
}

StagingBuffer::~StagingBuffer() {
  vkUnmapMemory(ctx_.device(), memory_);
  vkDestroyBuffer(ctx_.device(), buffer_, nullptr);
  vkFreeMemory(ctx_.device(), memory_, nullptr);
}

void StagingBuffer::flush() {
  if (coherent_) return;
  VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, memory_, 0, VK_WHOLE_SIZE};
  GDMR_VK_CHECK(vkFlushMappedMemoryRanges(ctx_.device(), 1, &range));
}

void StagingBuffer::invalidate() {
  if (coherent_) return;
  VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, memory_, 0, VK_WHOLE_SIZE};
  GDMR_VK_CHECK(vkInvalidateMappedMemoryRanges(ctx_.device(), 1, &range));
}

// ---- VkBufferBox ----

VkBufferBox::VkBufferBox(VkContext& ctx, VkDeviceSize bytes, std::string name)
    : ctx_(&ctx), size_(round16(bytes)), name_(std::move(name)) {
  const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                   VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT |
                                   VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT |
                                   VK_BUFFER_USAGE_INDEX_BUFFER_BIT;
  Allocation a = allocate(ctx, size_, usage, {{VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0}, {0, 0}}, true, name_);
  buffer_ = a.buffer;
  memory_ = a.memory;
  VkBufferDeviceAddressInfo info{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO, nullptr, buffer_};
  address_ = vkGetBufferDeviceAddress(ctx.device(), &info);
}

VkBufferBox::~VkBufferBox() { release(); }

VkBufferBox::VkBufferBox(VkBufferBox&& o) noexcept
    : ctx_(o.ctx_),
      buffer_(std::exchange(o.buffer_, VK_NULL_HANDLE)),
      memory_(std::exchange(o.memory_, VK_NULL_HANDLE)),
      size_(std::exchange(o.size_, 0)),
      address_(std::exchange(o.address_, 0)),
      name_(std::move(o.name_)) {}

VkBufferBox& VkBufferBox::operator=(VkBufferBox&& o) noexcept {
  if (this != &o) {
    release();
    ctx_ = o.ctx_;
    buffer_ = std::exchange(o.buffer_, VK_NULL_HANDLE);
    memory_ = std::exchange(o.memory_, VK_NULL_HANDLE);
    size_ = std::exchange(o.size_, 0);
    address_ = std::exchange(o.address_, 0);
    name_ = std::move(o.name_);
  }
  return *this;
}

void VkBufferBox::release() {
  if (buffer_ != VK_NULL_HANDLE) vkDestroyBuffer(ctx_->device(), buffer_, nullptr);
  if (memory_ != VK_NULL_HANDLE) vkFreeMemory(ctx_->device(), memory_, nullptr);
  buffer_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  size_ = 0;
  address_ = 0;
}

void VkBufferBox::upload_bytes(const void* src, VkDeviceSize bytes, VkDeviceSize offset) {
  require_valid(*this, "upload");
  if (offset > size_ || bytes > size_ - offset)
    throw std::out_of_range("upload of " + std::to_string(bytes) + " bytes at " + std::to_string(offset) +
                            " overruns buffer " + name_ + " (" + std::to_string(size_) + " bytes)");
  StagingBuffer& st = ctx_->staging();
  const auto* p = static_cast<const unsigned char*>(src);
  for (VkDeviceSize done = 0; done < bytes;) {
    const VkDeviceSize n = std::min(st.size(), bytes - done);
    std::memcpy(st.mapped(), p + done, n);
    st.flush();
    ctx_->submit_and_wait([&](VkCommandBuffer cmd) {
      full_barrier(cmd);
      const VkBufferCopy region{0, offset + done, n};
      vkCmdCopyBuffer(cmd, st.handle(), buffer_, 1, &region);
      full_barrier(cmd);
    });
    done += n;
  }
}

void VkBufferBox::download_bytes(void* dst, VkDeviceSize bytes, VkDeviceSize offset) const {
  require_valid(*this, "download");
  if (offset > size_ || bytes > size_ - offset)
    throw std::out_of_range("download of " + std::to_string(bytes) + " bytes at " + std::to_string(offset) +
                            " overruns buffer " + name_ + " (" + std::to_string(size_) + " bytes)");
  StagingBuffer& st = ctx_->staging();
  auto* p = static_cast<unsigned char*>(dst);
  for (VkDeviceSize done = 0; done < bytes;) {
    const VkDeviceSize n = std::min(st.size(), bytes - done);
    ctx_->submit_and_wait([&](VkCommandBuffer cmd) {
      full_barrier(cmd);
      const VkBufferCopy region{offset + done, 0, n};
      vkCmdCopyBuffer(cmd, buffer_, st.handle(), 1, &region);
      transfer_to_host_barrier(cmd);
    });
    st.invalidate();
    std::memcpy(p + done, st.mapped(), n);
    done += n;
  }
}

void VkBufferBox::fill(uint32_t value) {
  require_valid(*this, "fill");
  ctx_->submit_and_wait([&](VkCommandBuffer cmd) {
    full_barrier(cmd);
    vkCmdFillBuffer(cmd, buffer_, 0, VK_WHOLE_SIZE, value);
    full_barrier(cmd);
  });
}

void VkBufferBox::grow(VkDeviceSize new_bytes) {
  require_valid(*this, "grow");
  if (new_bytes <= size_) return;
  VkBufferBox bigger(*ctx_, new_bytes, name_);  // throws GpuMemoryError, leaving this buffer intact
  ctx_->submit_and_wait([&](VkCommandBuffer cmd) {
    full_barrier(cmd);
    const VkBufferCopy region{0, 0, size_};
    vkCmdCopyBuffer(cmd, buffer_, bigger.buffer_, 1, &region);
    vkCmdFillBuffer(cmd, bigger.buffer_, size_, VK_WHOLE_SIZE, 0);
    full_barrier(cmd);
  });
  *this = std::move(bigger);
}

}  // namespace gdmr
