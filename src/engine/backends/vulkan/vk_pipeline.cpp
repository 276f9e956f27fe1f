#include "backends/vulkan/vk_pipeline.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "backends/vulkan/vk_check.h"
#include "backends/vulkan/vk_context.h"

namespace gdmr {
namespace {

constexpr uint32_t kSpirvMagic = 0x07230203u;
constexpr uint32_t kOpExecutionMode = 16;
constexpr uint32_t kExecutionModeLocalSize = 17;

// The literal local_size_x of the module's (first) OpExecutionMode LocalSize; 1 when there is none.
uint32_t read_local_size_x(std::span<const uint32_t> spirv) {
  size_t i = 5;  // past the header
  while (i < spirv.size()) {
    const uint32_t words = spirv[i] >> 16, op = spirv[i] & 0xFFFFu;
    if (words == 0 || i + words > spirv.size()) break;
    if (op == kOpExecutionMode && words >= 6 && spirv[i + 2] == kExecutionModeLocalSize) return spirv[i + 3];
    i += words;
  }
  return 1;
}

void barrier(VkCommandBuffer cmd, VkPipelineStageFlags src_stage, VkAccessFlags src_access,
             VkPipelineStageFlags dst_stage, VkAccessFlags dst_access) {
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = src_access;
  mb.dstAccessMask = dst_access;
  vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

}  // namespace

ComputePipeline::ComputePipeline(VkContext& ctx, std::span<const uint32_t> spirv, uint32_t push_constant_bytes,
                                 std::string name)
    : ctx_(ctx), name_(std::move(name)), push_bytes_(push_constant_bytes) {
  if (spirv.size() < 5 || spirv[0] != kSpirvMagic)
    throw std::invalid_argument("pipeline " + name_ + ": not a SPIR-V module");
  if (push_bytes_ % 4 != 0 || push_bytes_ > kMaxPushConstantBytes || push_bytes_ > ctx.limits().maxPushConstantsSize)
    throw std::invalid_argument("pipeline " + name_ + ": push constants of " + std::to_string(push_bytes_) +
                                " bytes (must be a multiple of 4, at most " + std::to_string(kMaxPushConstantBytes) +
                                ")");
  local_size_x_ = std::max(1u, read_local_size_x(spirv));

  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  smci.codeSize = spirv.size_bytes();
  smci.pCode = spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  GDMR_VK_CHECK(vkCreateShaderModule(ctx.device(), &smci, nullptr, &module));

  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes_};
  VkPipelineLayoutCreateInfo lci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  lci.pushConstantRangeCount = push_bytes_ ? 1 : 0;
  lci.pPushConstantRanges = &range;
  VkResult r = vkCreatePipelineLayout(ctx.device(), &lci, nullptr, &layout_);
  if (r != VK_SUCCESS) {
    vkDestroyShaderModule(ctx.device(), module, nullptr);
    GDMR_VK_CHECK(r);
  }

  VkComputePipelineCreateInfo pci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  pci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  pci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  pci.stage.module = module;
  pci.stage.pName = "main";
  pci.layout = layout_;
  r = vkCreateComputePipelines(ctx.device(), VK_NULL_HANDLE, 1, &pci, nullptr, &pipeline_);
  vkDestroyShaderModule(ctx.device(), module, nullptr);  // the pipeline keeps what it needs
  if (r != VK_SUCCESS) {
    vkDestroyPipelineLayout(ctx.device(), layout_, nullptr);
    throw_vk_error(r, ("vkCreateComputePipelines(" + name_ + ")").c_str(), __FILE__, __LINE__);
  }
}

ComputePipeline::~ComputePipeline() {
  vkDestroyPipeline(ctx_.device(), pipeline_, nullptr);
  vkDestroyPipelineLayout(ctx_.device(), layout_, nullptr);
}

uint32_t ComputePipeline::groups_for(uint64_t items) const {
  const uint64_t groups = (items + local_size_x_ - 1) / local_size_x_;
  if (groups > ctx_.limits().maxComputeWorkGroupCount[0])
    throw std::length_error("pipeline " + name_ + ": " + std::to_string(items) + " items need " +
                            std::to_string(groups) + " work groups, the device allows " +
                            std::to_string(ctx_.limits().maxComputeWorkGroupCount[0]));
  return static_cast<uint32_t>(groups);
}

void ComputePipeline::push(VkCommandBuffer cmd, const void* data, uint32_t bytes) const {
  if (bytes > push_bytes_)
    throw std::invalid_argument("pipeline " + name_ + ": pushing " + std::to_string(bytes) +
                                " bytes into a push-constant block of " + std::to_string(push_bytes_));
  vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, bytes, data);
}

void ComputePipeline::dispatch(VkCommandBuffer cmd, uint32_t groups_x, uint32_t groups_y, uint32_t groups_z) const {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  vkCmdDispatch(cmd, groups_x, groups_y, groups_z);
}

void ComputePipeline::dispatch_indirect(VkCommandBuffer cmd, VkBuffer buffer, VkDeviceSize offset) const {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  vkCmdDispatchIndirect(cmd, buffer, offset);
}

void compute_barrier(VkCommandBuffer cmd) {
  barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
          VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT,
          VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT);
}

void transfer_to_compute_barrier(VkCommandBuffer cmd) {
  barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
          VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT,
          VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT);
}

void transfer_to_host_barrier(VkCommandBuffer cmd) {
  barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
          VK_ACCESS_HOST_READ_BIT);
}

void full_barrier(VkCommandBuffer cmd) {
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, 0, 1, &mb, 0,
                       nullptr, 0, nullptr);
}

void compute_to_transfer_barrier(VkCommandBuffer cmd) {
  barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
          VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT);
}

// ---- Profiler ----

Profiler::Profiler(VkContext& ctx, uint32_t max_timestamps) : ctx_(ctx), capacity_(max_timestamps) {
  if (ctx.timestamp_valid_bits() == 0 || capacity_ == 0) return;  // unsupported: everything below is a no-op
  VkQueryPoolCreateInfo qci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  qci.queryType = VK_QUERY_TYPE_TIMESTAMP;
  qci.queryCount = capacity_;
  GDMR_VK_CHECK(vkCreateQueryPool(ctx.device(), &qci, nullptr, &pool_));
}

Profiler::~Profiler() {
  if (pool_ != VK_NULL_HANDLE) vkDestroyQueryPool(ctx_.device(), pool_, nullptr);
}

void Profiler::reset(VkCommandBuffer cmd) {
  names_.clear();
  marks_.clear();
  used_ = 0;
  if (pool_ != VK_NULL_HANDLE) vkCmdResetQueryPool(cmd, pool_, 0, capacity_);
}

uint32_t Profiler::next_query() { return used_ < capacity_ ? used_++ : UINT32_MAX; }

// BOTTOM_OF_PIPE for both ends: the timestamp is taken once all earlier commands have finished, so a pass's
// interval starts when the previous pass is done, not when the new one merely got queued.
void Profiler::begin(VkCommandBuffer cmd, std::string_view name) {
  if (pool_ == VK_NULL_HANDLE) return;
  const uint32_t q = next_query();
  if (q == UINT32_MAX) return;
  auto it = std::find(names_.begin(), names_.end(), name);
  const uint32_t id = static_cast<uint32_t>(it - names_.begin());
  if (it == names_.end()) names_.emplace_back(name);
  vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_, q);
  marks_.push_back({id, q, UINT32_MAX});
}

void Profiler::end(VkCommandBuffer cmd, std::string_view name) {
  if (pool_ == VK_NULL_HANDLE) return;
  auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end()) return;
  const uint32_t id = static_cast<uint32_t>(it - names_.begin());
  for (auto m = marks_.rbegin(); m != marks_.rend(); ++m) {
    if (m->name != id || m->end_query != UINT32_MAX) continue;
    const uint32_t q = next_query();
    if (q == UINT32_MAX) return;
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_, q);
    m->end_query = q;
    return;
  }
}

std::vector<Profiler::Entry> Profiler::results() const {
  std::vector<Entry> out;
  if (pool_ == VK_NULL_HANDLE || used_ == 0) return out;
  std::vector<uint64_t> ticks(used_);
  GDMR_VK_CHECK(vkGetQueryPoolResults(ctx_.device(), pool_, 0, used_, ticks.size() * sizeof(uint64_t), ticks.data(),
                                      sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  const uint32_t bits = ctx_.timestamp_valid_bits();
  const uint64_t mask = bits >= 64 ? ~uint64_t(0) : (uint64_t(1) << bits) - 1;
  out.resize(names_.size());
  for (size_t i = 0; i < names_.size(); ++i) out[i].name = names_[i];
  for (const Mark& m : marks_) {
    if (m.end_query == UINT32_MAX) continue;
    const uint64_t dt = (ticks[m.end_query] - ticks[m.begin_query]) & mask;  // the mask handles counter wrap
    out[m.name].ms += static_cast<double>(dt) * ctx_.timestamp_period_ns() * 1e-6;
    out[m.name].count++;
  }
  return out;
}

}  // namespace gdmr
