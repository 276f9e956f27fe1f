#include "backends/vulkan/vk_buffer_set.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "backends/vulkan/vk_context.h"
#include "backends/vulkan/vk_pipeline.h"

namespace gdmr {
namespace {
// GDMR_TRACE_GROWTH=1: one line on stderr per block allocated or freed ("alloc" / "free", name, MiB), for the
// scale runs' diagnostics.
void trace_growth(const char* what, const VkBufferBox& block) {
  static const bool on = [] {
    const char* e = std::getenv("GDMR_TRACE_GROWTH");
    return e && *e && *e != '0';
  }();
  if (on) std::fprintf(stderr, "%s %s %.1f MiB\n", what, block.name().c_str(), block.size() / 1048576.0);
}
std::string mib(uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", bytes / 1048576.0);
  return buf;
}
}  // namespace

VkBufferBox VkBufferSet::allocate(VkDeviceSize bytes, const std::string& name) {
  const auto t0 = std::chrono::steady_clock::now();
  VkBufferBox block(*ctx_, bytes, name);
  time("host: growth, of which allocating", t0);
  trace_growth("alloc", block);
  return block;
}
void VkBufferSet::release(VkBufferBox& block) {
  const auto t0 = std::chrono::steady_clock::now();
  trace_growth("free", block);
  block = VkBufferBox();
  time("host: growth, of which freeing", t0);
}

void VkBufferSet::reset(VkContext& ctx, uint64_t budget, uint64_t fixed_bytes) {
  pending_.clear();
  for (auto& b : buf_) b = VkBufferBox();
  ctx_ = &ctx;
  budget_ = budget;
  fixed_ = fixed_bytes;
  peak_ = 0;
}

void VkBufferSet::create(uint32_t b, VkDeviceSize bytes, const char* name) {
  check_budget(bytes, name);
  buf_[b] = VkBufferBox(*ctx_, bytes, name);
  note_peak();
}

// --gpu-memory: growing past the budget ends the run with a LimitError naming the buffer, before allocating.
void VkBufferSet::check_budget(VkDeviceSize extra, const char* what) const {
  if (!budget_) return;
  const uint64_t after = fixed_ + bytes() + extra;
  if (after > budget_)
    throw LimitError("GPU memory budget of " + mib(budget_) + " MiB exceeded: growing " + what + " would hold " +
                     mib(after) + " MiB");
}

uint64_t VkBufferSet::bytes() const {
  uint64_t total = 0;
  for (const auto& b : buf_) total += b.size();
  return total;
}
uint64_t VkBufferSet::peak_bytes() const { return std::max(peak_, fixed_ + bytes()); }
void VkBufferSet::note_peak() {
  uint64_t held = fixed_ + bytes();
  for (const Pending& g : pending_) held += g.old.size();
  peak_ = std::max(peak_, held);
}

// The pending fill (and copy) of buffer b, or nullptr.
VkBufferSet::Pending* VkBufferSet::pending_for(uint32_t b) {
  auto it = std::find_if(pending_.begin(), pending_.end(), [&](const Pending& g) { return g.target == buf_[b].handle(); });
  return it == pending_.end() ? nullptr : &*it;
}

// Frees buffer b and allocates `bytes` in its place, to be zero-filled (and, where its old block still waited,
// copied) by the next flush. On failure b gets `fallback` bytes back (what was just freed) and the error goes on.
void VkBufferSet::replace(uint32_t b, VkDeviceSize bytes, VkDeviceSize fallback) {
  Pending* pending = pending_for(b);
  const std::string name = buf_[b].name();
  release(buf_[b]);
  auto retarget = [&] {
    if (pending) pending->target = buf_[b].handle();
    else pending_.push_back({VkBufferBox(), buf_[b].handle(), 0});
  };
  try {
    buf_[b] = allocate(bytes, name);
  } catch (...) {
    buf_[b] = VkBufferBox(*ctx_, fallback, name);
    retarget();
    throw;
  }
  retarget();
}

bool VkBufferSet::ensure(uint32_t b, VkDeviceSize bytes, bool keep, bool exact) {
  if (buf_[b].size() >= bytes) return false;
  const VkDeviceSize old = buf_[b].size();
  const VkDeviceSize grown = exact ? bytes : std::max<VkDeviceSize>(bytes, old + old / 2);
  check_budget(grown - old, buf_[b].name().c_str());
  if (!keep || pending_for(b)) {
    // Nothing in the block needs keeping (scratch, or grown since the last flush and not yet filled).
    replace(b, grown, old);
    note_peak();
    return true;
  }
  VkBufferBox bigger = allocate(grown, buf_[b].name());  // throws GpuMemoryError, leaving this buffer intact
  pending_.push_back({std::move(buf_[b]), bigger.handle(), old});
  buf_[b] = std::move(bigger);
  note_peak();
  flush();  // the old block goes now: see the header
  return true;
}

bool VkBufferSet::shrink_scratch(uint32_t b, VkDeviceSize bytes) {
  if (buf_[b].size() <= 2 * bytes) return false;
  replace(b, bytes, buf_[b].size());
  return true;
}

bool VkBufferSet::flush() {
  if (pending_.empty()) return false;
  const auto t0 = std::chrono::steady_clock::now();
  ctx_->submit_and_wait([&](VkCommandBuffer cmd) {
    full_barrier(cmd);
    for (const Pending& g : pending_) {
      if (g.keep) {
        const VkBufferCopy region{0, 0, g.keep};
        vkCmdCopyBuffer(cmd, g.old.handle(), g.target, 1, &region);
      }
      vkCmdFillBuffer(cmd, g.target, g.keep, VK_WHOLE_SIZE, 0);
    }
    full_barrier(cmd);
  });
  time("host: growth, of which copy + zero-fill submits", t0);
  const auto t1 = std::chrono::steady_clock::now();
  for (const Pending& g : pending_)
    if (g.old.valid()) trace_growth("free", g.old);  // a kept array's old block, copied from above
  pending_.clear();
  time("host: growth, of which freeing", t1);
  return true;
}

}  // namespace gdmr
