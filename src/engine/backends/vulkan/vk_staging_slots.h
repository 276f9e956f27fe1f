// Host-visible staging slots for the GPU mesh transfers of the Vulkan backend (see the class comment).
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "vk_buffer.h"
#include "vk_context.h"
#include "vk_pipeline.h"
#include "../../refine/gpu_transfer.h"

namespace gdmr {

// Host-visible slots for the chunked, overlapped mesh transfers (refine/gpu_host.h gpu_download_arrays /
// gpu_upload_arrays), each with its own command buffer and fence: the GPU copies one chunk while host threads copy
// the one before into place. Kept for the backend's life, reallocated only when a larger mesh wants larger slots.
class VkStagingSlots {
 public:
  static constexpr uint32_t kSlots = 3;
  explicit VkStagingSlots(VkContext& ctx) : ctx_(ctx) {}

  // Slots for transfers of `total` bytes (gpu_staging_slot_bytes).
  void prepare(uint64_t total) {
    const uint64_t want = gpu_staging_slot_bytes(total);
    chunk_ = want;  // slots larger than that (from a larger mesh before) serve as they are
    if (want <= bytes_) return;
    slot_.clear();
    bytes_ = 0;
    for (uint32_t k = 0; k < kSlots; ++k)
      slot_.push_back({std::make_unique<StagingBuffer>(ctx_, want), std::make_unique<CommandBuffer>(ctx_), false});
    bytes_ = want;
  }
  void bind(const VkBufferBox* buffers) { buf_ = buffers; }

  uint32_t slots() const { return kSlots; }
  uint64_t slot_bytes() const { return chunk_; }
  void* host(uint32_t s) const { return slot_[s].st->mapped(); }
  void start_download(uint32_t s, uint32_t b, uint64_t offset, uint64_t bytes) {
    Slot& sl = slot_[s];
    VkCommandBuffer cmd = sl.cb->begin();
    full_barrier(cmd);
    const VkBufferCopy region{offset, 0, bytes};
    vkCmdCopyBuffer(cmd, buf_[b].handle(), sl.st->handle(), 1, &region);
    transfer_to_host_barrier(cmd);
    sl.cb->submit();
    sl.download = true;
  }
  void start_upload(uint32_t s, uint32_t b, uint64_t offset, uint64_t bytes) {
    Slot& sl = slot_[s];
    sl.st->flush();
    VkCommandBuffer cmd = sl.cb->begin();
    full_barrier(cmd);
    const VkBufferCopy region{0, offset, bytes};
    vkCmdCopyBuffer(cmd, sl.st->handle(), buf_[b].handle(), 1, &region);
    full_barrier(cmd);
    sl.cb->submit();
    sl.download = false;
  }
  void wait(uint32_t s) {
    Slot& sl = slot_[s];
    sl.cb->wait();
    if (sl.download) sl.st->invalidate();
  }

 private:
  struct Slot {
    std::unique_ptr<StagingBuffer> st;
    std::unique_ptr<CommandBuffer> cb;
    bool download;
  };
  VkContext& ctx_;
  std::vector<Slot> slot_;
  uint64_t bytes_ = 0;  // each slot's size
  uint64_t chunk_ = 0;  // the chunk size of the current transfer (<= bytes_)
  const VkBufferBox* buf_ = nullptr;
};

}  // namespace gdmr
