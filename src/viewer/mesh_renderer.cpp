#include "mesh_renderer.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "backends/vulkan/vk_check.h"
#include "flat_frag.spv.h"
#include "gpu_device.h"
#include "markers_frag.spv.h"
#include "markers_vert.spv.h"
#include "mesh_vert.spv.h"
#include "segments_vert.spv.h"

namespace gdmr {

namespace {

// Mirrors the push-constant block of shaders/draw_common.glsl (std430 offsets: dvec2 at 32, vec4 at 80).
struct DrawParams {
  uint64_t points = 0, tri_v = 0, tri_angle = 0, items = 0;
  double cx = 0, cy = 0;
  float sx = 1, sy = 1, ox = 0, oy = 0;
  float px_to_clip_x = 1, px_to_clip_y = 1;
  float size_px = 1;
  uint32_t mode = 0;
  float colour[4] = {0, 0, 0, 1};
};
static_assert(sizeof(DrawParams) == 96, "DrawParams must match shaders/draw_common.glsl");
constexpr uint32_t kModeFill = 0, kModeFlat = 1;

VkShaderModule make_module(VkDevice dev, const uint32_t* words, size_t count) {
  VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  ci.codeSize = count * 4;
  ci.pCode = words;
  VkShaderModule m = VK_NULL_HANDLE;
  GDMR_VK_CHECK(vkCreateShaderModule(dev, &ci, nullptr, &m));
  return m;
}

}  // namespace

MeshRenderer::MeshRenderer(GpuDevice& gpu, VkRenderPass render_pass)
    : device_(gpu.device()), render_pass_(render_pass) {
  VkPushConstantRange range{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(DrawParams)};
  VkPipelineLayoutCreateInfo lci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  lci.pushConstantRangeCount = 1;
  lci.pPushConstantRanges = &range;
  GDMR_VK_CHECK(vkCreatePipelineLayout(device_, &lci, nullptr, &layout_));
  fill_ = make_pipeline(gdmr_viewer_mesh_vert, std::size(gdmr_viewer_mesh_vert), gdmr_viewer_flat_frag,
                        std::size(gdmr_viewer_flat_frag), VK_POLYGON_MODE_FILL, false);
  if (gpu.has_wireframe())
    wire_ = make_pipeline(gdmr_viewer_mesh_vert, std::size(gdmr_viewer_mesh_vert), gdmr_viewer_flat_frag,
                          std::size(gdmr_viewer_flat_frag), VK_POLYGON_MODE_LINE, true);
  segments_ = make_pipeline(gdmr_viewer_segments_vert, std::size(gdmr_viewer_segments_vert), gdmr_viewer_flat_frag,
                            std::size(gdmr_viewer_flat_frag), VK_POLYGON_MODE_FILL, false);
  markers_ = make_pipeline(gdmr_viewer_markers_vert, std::size(gdmr_viewer_markers_vert), gdmr_viewer_markers_frag,
                           std::size(gdmr_viewer_markers_frag), VK_POLYGON_MODE_FILL, true);
}

MeshRenderer::~MeshRenderer() {
  for (VkPipeline p : {fill_, wire_, segments_, markers_})
    if (p) vkDestroyPipeline(device_, p, nullptr);
  vkDestroyPipelineLayout(device_, layout_, nullptr);
}

VkPipeline MeshRenderer::make_pipeline(const uint32_t* vert, size_t vert_words, const uint32_t* frag,
                                       size_t frag_words, VkPolygonMode mode, bool blend) const {
  VkShaderModule vs = make_module(device_, vert, vert_words), fs = make_module(device_, frag, frag_words);
  VkPipelineShaderStageCreateInfo stages[2]{};
  stages[0] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vs, "main"};
  stages[1] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fs, "main"};
  VkPipelineVertexInputStateCreateInfo vin{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  vp.viewportCount = 1;
  vp.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = mode;
  rs.cullMode = VK_CULL_MODE_NONE;  // the y flip makes counter-clockwise triangles clockwise on screen: draw both
  rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  rs.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineColorBlendAttachmentState att{};
  att.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  if (blend) {
    att.blendEnable = VK_TRUE;
    att.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
    att.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    att.colorBlendOp = VK_BLEND_OP_ADD;
    att.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    att.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    att.alphaBlendOp = VK_BLEND_OP_ADD;
  }
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = 1;
  cb.pAttachments = &att;
  const VkDynamicState dyn[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  ds.dynamicStateCount = 2;
  ds.pDynamicStates = dyn;
  VkGraphicsPipelineCreateInfo pci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  pci.stageCount = 2;
  pci.pStages = stages;
  pci.pVertexInputState = &vin;
  pci.pInputAssemblyState = &ia;
  pci.pViewportState = &vp;
  pci.pRasterizationState = &rs;
  pci.pMultisampleState = &ms;
  pci.pColorBlendState = &cb;
  pci.pDynamicState = &ds;
  pci.layout = layout_;
  pci.renderPass = render_pass_;
  VkPipeline p = VK_NULL_HANDLE;
  const VkResult r = vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &pci, nullptr, &p);
  vkDestroyShaderModule(device_, vs, nullptr);
  vkDestroyShaderModule(device_, fs, nullptr);
  GDMR_VK_CHECK(r);
  return p;
}

void MeshRenderer::prepare(VkCommandBuffer cmd) const {
  VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  b.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT, 0, 1, &b, 0, nullptr,
                       0, nullptr);
}

void MeshRenderer::draw(VkCommandBuffer cmd, const DrawSource& src, const ClipTransform& t, VkExtent2D extent,
                        const PixelRect& view, const DrawToggles& toggles) const {
  if (!src.valid || extent.width == 0 || extent.height == 0) return;
  VkViewport viewport{0, 0, float(extent.width), float(extent.height), 0, 1};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  const int32_t x0 = std::clamp<int32_t>(static_cast<int32_t>(std::floor(view.x)), 0, int32_t(extent.width));
  const int32_t y0 = std::clamp<int32_t>(static_cast<int32_t>(std::floor(view.y)), 0, int32_t(extent.height));
  const int32_t x1 = std::clamp<int32_t>(static_cast<int32_t>(std::ceil(view.x + view.w)), x0, int32_t(extent.width));
  const int32_t y1 = std::clamp<int32_t>(static_cast<int32_t>(std::ceil(view.y + view.h)), y0, int32_t(extent.height));
  if (x1 <= x0 || y1 <= y0) return;
  VkRect2D scissor{{x0, y0}, {uint32_t(x1 - x0), uint32_t(y1 - y0)}};
  vkCmdSetScissor(cmd, 0, 1, &scissor);

  DrawParams p;
  p.points = src.points;
  p.tri_v = src.tri_v;
  p.tri_angle = src.tri_angle;
  p.cx = t.cx;
  p.cy = t.cy;
  p.sx = t.sx;
  p.sy = t.sy;
  p.ox = t.ox;
  p.oy = t.oy;
  p.px_to_clip_x = 2.0f / float(extent.width);
  p.px_to_clip_y = 2.0f / float(extent.height);
  const VkShaderStageFlags stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  auto push = [&] { vkCmdPushConstants(cmd, layout_, stages, 0, sizeof p, &p); };

  if (toggles.fill && src.num_triangles) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, fill_);
    p.mode = kModeFill;
    push();
    vkCmdDraw(cmd, 3 * src.num_triangles, 1, 0, 0);
  }
  if (toggles.wireframe && wire_ && src.num_triangles) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, wire_);
    p.mode = kModeFlat;
    // Translucent, so a region too dense to resolve darkens instead of turning solid black.
    const float c[4] = {0.05f, 0.05f, 0.08f, toggles.fill ? 0.45f : 0.8f};
    std::copy(c, c + 4, p.colour);
    push();
    vkCmdDraw(cmd, 3 * src.num_triangles, 1, 0, 0);
  }
  if (toggles.segments) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, segments_);
    p.mode = kModeFlat;
    p.items = src.edges;
    p.size_px = toggles.segment_width_px;
    const float c[4] = {0, 0, 0, 1};
    std::copy(c, c + 4, p.colour);
    push();
    vkCmdDrawIndirect(cmd, src.edge_draw, 0, 1, sizeof(VkDrawIndirectCommand));
  }
  if (toggles.markers && src.num_markers) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, markers_);
    p.items = src.markers;
    p.size_px = toggles.marker_size_px;
    push();
    vkCmdDraw(cmd, 6, src.num_markers, 0, 0);
  }
}

}  // namespace gdmr
