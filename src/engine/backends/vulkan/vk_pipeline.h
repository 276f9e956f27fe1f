// Compute pipelines without descriptor sets: a shader gets every buffer as a device address in its push
// constants (at most 128 bytes, the minimum every Vulkan device guarantees), so binding a pass is one
// vkCmdBindPipeline plus one vkCmdPushConstants, and no array is capped by a binding's range.
// Also here: the barriers between passes and a timestamp Profiler.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace gdmr {

class VkContext;

class ComputePipeline {
 public:
  static constexpr uint32_t kMaxPushConstantBytes = 128;

  // `spirv`: a compute module with entry point "main" (see gdmr_shaders.h). `push_constant_bytes`: size of its
  // push-constant block, a multiple of 4, at most 128 (0: none). `name` appears in error messages.
  ComputePipeline(VkContext& ctx, std::span<const uint32_t> spirv, uint32_t push_constant_bytes,
                  std::string name = "compute");
  ~ComputePipeline();
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;

  VkPipeline handle() const { return pipeline_; }
  VkPipelineLayout layout() const { return layout_; }
  const std::string& name() const { return name_; }
  // local_size_x as the module declares it (1 when it is not a literal).
  uint32_t local_size_x() const { return local_size_x_; }
  // Work groups for `items` invocations in x: ceil(items / local_size_x). Throws when that exceeds the device's
  // maxComputeWorkGroupCount[0] (the pass must then tile its work).
  uint32_t groups_for(uint64_t items) const;

  void push(VkCommandBuffer cmd, const void* data, uint32_t bytes) const;
  template <class T>
  void push(VkCommandBuffer cmd, const T& constants) const {
    static_assert(std::is_trivially_copyable_v<T> && sizeof(T) <= kMaxPushConstantBytes);
    push(cmd, &constants, static_cast<uint32_t>(sizeof(T)));
  }
  // Binds the pipeline and dispatches. Push constants recorded before (push) stay valid across the bind.
  void dispatch(VkCommandBuffer cmd, uint32_t groups_x, uint32_t groups_y = 1, uint32_t groups_z = 1) const;
  // Group counts come from a VkDispatchIndirectCommand (3 x uint32) at `offset` in `buffer`, written by an
  // earlier pass (follow that pass with compute_barrier, which covers indirect-argument reads).
  void dispatch_indirect(VkCommandBuffer cmd, VkBuffer buffer, VkDeviceSize offset) const;

 private:
  VkContext& ctx_;
  std::string name_;
  uint32_t push_bytes_ = 0;
  uint32_t local_size_x_ = 1;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

// Shader writes of earlier dispatches become visible to later dispatches (reads, writes, atomics) and to
// indirect-argument reads.
void compute_barrier(VkCommandBuffer cmd);
// Copies/fills (vkCmdCopyBuffer, vkCmdFillBuffer) -> later dispatches.
void transfer_to_compute_barrier(VkCommandBuffer cmd);
// Dispatches -> later copies (e.g. reading a counter back in the same command buffer).
void compute_to_transfer_barrier(VkCommandBuffer cmd);
// Copies -> host reads of a mapped buffer after the submit's fence.
void transfer_to_host_barrier(VkCommandBuffer cmd);
// Everything earlier on the queue (previous submits included) is finished and visible before what follows, and
// what follows is visible to everything later: for the rare growth and transfer submits, where it costs nothing.
void full_barrier(VkCommandBuffer cmd);

// Named GPU timestamps around passes. Usage per recording:
//   prof.reset(cmd); prof.begin(cmd, "classify"); ...dispatch...; prof.end(cmd, "classify"); ... submit, wait;
//   for (auto& e : prof.results()) print(e.name, e.ms);
// A name used several times accumulates. On a queue without timestamps (timestamp_valid_bits == 0) every call
// is a no-op and results() is empty; supported() says which.
class Profiler {
 public:
  struct Entry {
    std::string name;
    double ms = 0;       // total over all begin/end pairs of this name
    uint32_t count = 0;  // number of pairs
  };

  explicit Profiler(VkContext& ctx, uint32_t max_timestamps = 512);
  ~Profiler();
  Profiler(const Profiler&) = delete;
  Profiler& operator=(const Profiler&) = delete;

  bool supported() const { return pool_ != VK_NULL_HANDLE; }
  void reset(VkCommandBuffer cmd);  // before the first begin() of a recording: forgets the previous marks
  void begin(VkCommandBuffer cmd, std::string_view name);
  void end(VkCommandBuffer cmd, std::string_view name);
  // After the command buffer completed. Entries in order of first begin(); marks past max_timestamps and
  // unmatched begins are dropped.
  std::vector<Entry> results() const;

 private:
  struct Mark {
    uint32_t name;        // index into names_
    uint32_t begin_query;
    uint32_t end_query;   // UINT32_MAX while open
  };
  uint32_t next_query();

  VkContext& ctx_;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  uint32_t capacity_ = 0;
  uint32_t used_ = 0;
  std::vector<std::string> names_;
  std::vector<Mark> marks_;
};

}  // namespace gdmr
