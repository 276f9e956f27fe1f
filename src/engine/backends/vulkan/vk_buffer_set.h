// The Vulkan backend's table buffers (GDMR_BUF_* order) and how they grow, apart from the passes that use them.
//
// Growth is deferred and batched: ensure() allocates a new block at once, and one submit (flush) copies the kept
// parts and zero-fills everything grown since the last flush, so a reserve that grows a dozen scratch buffers is
// one submit, not a dozen. Scratch buffers are freed before their new block is allocated (the old and the new are
// never held together). A kept buffer (a mesh array) is flushed at once instead: its old block is held only for
// its own copy, so a reserve never holds the old blocks of all six mesh arrays at the same time (the peak).
#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <vector>

#include "vk_buffer.h"
#include "../../core/layout.h"

namespace gdmr {

class VkContext;

class VkBufferSet {
 public:
  // Frees every buffer (a reused backend frees the previous run's first); `budget` (bytes, 0: none) bounds what
  // the set plus `fixed_bytes` of the caller's own buffers may hold.
  void reset(VkContext& ctx, uint64_t budget, uint64_t fixed_bytes);
  // Allocates buffer b at load (contents undefined), within the budget.
  void create(uint32_t b, VkDeviceSize bytes, const char* name);

  VkBufferBox& operator[](uint32_t b) { return buf_[b]; }
  const VkBufferBox& operator[](uint32_t b) const { return buf_[b]; }
  void swap(uint32_t a, uint32_t b) { std::swap(buf_[a], buf_[b]); }
  const VkBufferBox* data() const { return buf_; }

  // Grows buffer b to at least `bytes`: exactly that with `exact`, else geometrically (at least 1.5x, so repeated
  // growth stays amortised). `keep`: the contents must survive (copied, then the rest zero-filled); otherwise
  // the new block is only zero-filled. Returns true when the block changed (its device address with it).
  // Throws LimitError past the budget (before allocating) or GpuMemoryError, leaving b as it was.
  bool ensure(uint32_t b, VkDeviceSize bytes, bool keep, bool exact = false);
  // Replaces scratch buffer b by a zero-filled block of `bytes` when it holds more than twice that (a pool the
  // mesh no longer needs that large). Returns true when the block changed.
  bool shrink_scratch(uint32_t b, VkDeviceSize bytes);
  // One submit: every pending copy and zero fill; the old blocks are freed. No-op when nothing is pending.
  bool flush();  // true when something was pending

  // With --profile: where growth spends its time, as host-time records (allocating blocks, freeing them, and the
  // copy + zero-fill submits), each a part of the backend's "host: buffer growth".
  using Timer = std::function<void(const char*, std::chrono::steady_clock::time_point)>;
  void set_timer(Timer timer) { timer_ = std::move(timer); }

  uint64_t bytes() const;       // held now by the set (old blocks awaiting a copy excluded)
  uint64_t peak_bytes() const;  // the most held at once since reset, old blocks awaiting a copy included

 private:
  struct Pending {  // a new block (target) waiting for its copy from `old` (keep bytes) and its zero fill
    VkBufferBox old;
    VkBuffer target;
    VkDeviceSize keep;
  };
  void check_budget(VkDeviceSize extra, const char* what) const;
  void note_peak();
  Pending* pending_for(uint32_t b);
  void replace(uint32_t b, VkDeviceSize bytes, VkDeviceSize fallback);
  VkBufferBox allocate(VkDeviceSize bytes, const std::string& name);
  void release(VkBufferBox& block);
  void time(const char* what, std::chrono::steady_clock::time_point t0) const {
    if (timer_) timer_(what, t0);
  }

  VkContext* ctx_ = nullptr;
  uint64_t budget_ = 0, fixed_ = 0, peak_ = 0;
  VkBufferBox buf_[GDMR_NUM_BUFFERS];
  std::vector<Pending> pending_;
  Timer timer_;
};

}  // namespace gdmr
