// What the Vulkan backend keeps about its passes: the names of the passes recorded in the current submit, so that
// a failure names the pass (or the step after it) where it happened, and with --profile the GPU time of each pass
// and the host time of each host step, for `gdmr --profile` and bench_backends.
#pragma once
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "vk_check.h"
#include "vk_context.h"
#include "vk_pipeline.h"
#include "../../refine/pass_profile.h"

namespace gdmr {

class VkPassLog {
 public:
  void enable_profiling(VkContext& ctx) { profiler_ = std::make_unique<Profiler>(ctx, 4096); }

  // Around one submit: new_submit() before recording, reset(cmd) first in the recording, collect() after the wait.
  void new_submit() { passes_.clear(); }
  void reset(VkCommandBuffer cmd) {
    if (profiler_) profiler_->reset(cmd);
  }
  void collect() {
    if (!profiler_) return;
    for (const auto& e : profiler_->results()) profile_.add(e.name, e.ms, e.count);
  }

  // A pass recorded into the current submit, timed with --profile.
  void begin(VkCommandBuffer cmd, const char* name) {
    if (passes_.find(name) == std::string::npos) passes_ += (passes_.empty() ? "" : ", ") + std::string(name);
    if (profiler_) profiler_->begin(cmd, name);
  }
  void end(VkCommandBuffer cmd, const char* name) {
    if (profiler_) profiler_->end(cmd, name);
  }

  // With --profile, host-side time of a host step (the resident loop's waits, buffer growth), beside the passes.
  void host_time(const char* name, std::chrono::steady_clock::time_point t0) {
    if (profiler_) profile_.add_host_time(name, t0);
  }

  std::vector<PassProfile> profile() const { return profile_.longest_first(); }

  // A failure of the submit itself: re-thrown (same type) naming its passes.
  [[noreturn]] void rethrow_in_submit(const VulkanError& e) const {
    const std::string what = std::string(e.what()) + " [during pass " + passes_ + "]";
    if (dynamic_cast<const DeviceLostError*>(&e)) throw DeviceLostError(what, e.result());
    throw VulkanError(what, e.result());
  }
  // A failure elsewhere in a Backend step (a download, an upload, a buffer growing): named by the step and the
  // passes submitted last, because a device lost during those passes may first be reported by the next transfer.
  [[noreturn]] void rethrow_in_step(const VulkanError& e, const char* step) const {
    const std::string what = std::string(e.what()) + " [during step " + step +
                             (passes_.empty() ? "" : ", after GPU passes " + passes_) + "]";
    if (dynamic_cast<const DeviceLostError*>(&e)) throw DeviceLostError(what, e.result());
    throw VulkanError(what, e.result());
  }

 private:
  std::unique_ptr<Profiler> profiler_;
  PassProfiles profile_;
  std::string passes_;  // the passes recorded in the current submit, for error messages
};

}  // namespace gdmr
