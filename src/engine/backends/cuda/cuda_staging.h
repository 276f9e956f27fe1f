// Pinned staging slots for the CUDA backend's mesh transfers (see the class comment); the Vulkan backend's
// counterpart is backends/vulkan/vk_staging_slots.h.
#pragma once
#include <cuda_runtime_api.h>

#include <cstdint>

#include "cuda_buffer.h"
#include "cuda_check.h"
#include "../../refine/gpu_transfer.h"

namespace gdmr {

// Pinned host slots for the chunked, overlapped mesh transfers (refine/gpu_host.h gpu_download_arrays /
// gpu_upload_arrays). The copies go on the legacy default stream, so they follow every kernel launched before
// them, and each slot's event says when its copy is done. Kept for the backend's life (pinning costs a few ms per
// 10 MiB), reallocated only when a larger mesh wants larger slots.
class CudaStaging {
 public:
  static constexpr uint32_t kSlots = 3;
  CudaStaging() = default;
  CudaStaging(const CudaStaging&) = delete;
  CudaStaging& operator=(const CudaStaging&) = delete;
  ~CudaStaging() { release(); }

  // Slots for transfers of `total` bytes (gpu_staging_slot_bytes).
  void prepare(uint64_t total) {
    const uint64_t want = gpu_staging_slot_bytes(total);
    chunk_ = want;  // slots larger than that (from a larger mesh before) serve as they are
    if (want <= bytes_) return;
    release();
    for (Slot& s : slot_) {
      GDMR_CUDA_CHECK(cudaHostAlloc(&s.host, want, cudaHostAllocDefault));
      GDMR_CUDA_CHECK(cudaEventCreateWithFlags(&s.done, cudaEventDisableTiming));
    }
    bytes_ = want;
  }
  void bind(CudaBuffer* buffers) { buf_ = buffers; }

  uint32_t slots() const { return kSlots; }
  uint64_t slot_bytes() const { return chunk_; }
  void* host(uint32_t s) const { return slot_[s].host; }
  void start_download(uint32_t s, uint32_t b, uint64_t offset, uint64_t bytes) {
    GDMR_CUDA_CHECK(cudaMemcpyAsync(slot_[s].host, static_cast<const char*>(buf_[b].data()) + offset, bytes,
                                    cudaMemcpyDeviceToHost, 0));
    GDMR_CUDA_CHECK(cudaEventRecord(slot_[s].done, 0));
  }
  void start_upload(uint32_t s, uint32_t b, uint64_t offset, uint64_t bytes) {
    GDMR_CUDA_CHECK(cudaMemcpyAsync(static_cast<char*>(buf_[b].data()) + offset, slot_[s].host, bytes,
                                    cudaMemcpyHostToDevice, 0));
    GDMR_CUDA_CHECK(cudaEventRecord(slot_[s].done, 0));
  }
  void wait(uint32_t s) { GDMR_CUDA_CHECK(cudaEventSynchronize(slot_[s].done)); }

 private:
  struct Slot {
    void* host = nullptr;
    cudaEvent_t done = nullptr;
  };
  void release() noexcept {
    for (Slot& s : slot_) {
      if (s.host) (void)cudaFreeHost(s.host);
      if (s.done) (void)cudaEventDestroy(s.done);
      s = Slot{};
    }
    bytes_ = 0;
  }
  Slot slot_[kSlots];
  uint64_t bytes_ = 0;  // each slot's size
  uint64_t chunk_ = 0;  // the chunk size of the current transfer (<= bytes_)
  CudaBuffer* buf_ = nullptr;
};

}  // namespace gdmr
