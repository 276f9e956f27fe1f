// Everything the renderer draws, as device buffers, refreshed once per refinement step (never per frame):
//  * the mesh arrays: the Vulkan backend's own points/tri_v buffers (drawn in place: no copy), or, for the cpu
//    backend, viewer-owned buffers the host mesh is uploaded to after each step (the one allowed copy);
//  * the digest (shaders/digest.comp): per-triangle smallest angle (the fill colour), the list of subsegment edges
//    with its indirect-draw count, the smallest angle overall, a 1-degree histogram of smallest angles and the
//    mean quality. It runs on the GPU over all triangles once per step and reads back 272 bytes plus one float per
//    256 triangles, so the histogram panel is live at every iteration even with millions of triangles;
//  * markers for the last iteration's candidates and winners (host data from the Refiner, uploaded).
// Call refresh() only while no frame is in flight (Swapchain::wait_frames): it rewrites buffers frames read.
#pragma once
#include <array>
#include <cstdint>
#include <memory>

#include <vulkan/vulkan.h>

#include "backends/vulkan/vk_buffer.h"
#include "backends/vulkan/vk_pipeline.h"

namespace gdmr {

class Session;
class VkContext;

constexpr uint32_t kAngleBins = 60;  // 1-degree bins of the smallest angle, 0..60

// One candidate marker (struct Marker in shaders/markers.vert, 32 bytes).
struct Marker {
  double x = 0, y = 0;
  uint32_t flags = 0;  // kMarker*
  uint32_t pad[3] = {};
};
static_assert(sizeof(Marker) == 32, "Marker must match shaders/markers.vert");
constexpr uint32_t kMarkerCircumcenter = 1, kMarkerWinner = 2;

// What the digest measured over the whole mesh.
struct MeshDigest {
  uint32_t triangles = 0;
  float min_angle_deg = 0;      // smallest angle of any triangle
  double mean_quality = 0;      // mean of 4 sqrt(3) A / sum l^2
  std::array<uint32_t, kAngleBins> histogram{};  // triangles by smallest angle, 1-degree bins
  uint32_t segment_edges = 0;   // triangle edges on input segments (interior subsegments count twice)
  uint32_t candidates = 0, winners = 0, split_candidates = 0, split_winners = 0;
  double seconds = 0;           // refresh time (upload for cpu + digest + readback)
};

// Device addresses and counts for one frame's draws.
struct DrawSource {
  bool valid = false;
  VkDeviceAddress points = 0, tri_v = 0, tri_angle = 0, edges = 0, markers = 0;
  VkBuffer edge_draw = VK_NULL_HANDLE;  // VkDrawIndirectCommand at offset 0: 6 vertices x edge-count instances
  uint32_t num_triangles = 0, num_markers = 0;
};

class MeshGpuView {
 public:
  explicit MeshGpuView(VkContext& ctx);
  ~MeshGpuView();

  void refresh(const Session& s);
  void clear() { source_ = {}; digest_ = {}; }
  const DrawSource& source() const { return source_; }
  const MeshDigest& digest() const { return digest_; }

 private:
  void upload_host_mesh(const Session& s);
  void run_digest(VkDeviceAddress points, VkDeviceAddress tri_v, VkDeviceAddress tri_seg, uint32_t nt);
  void upload_markers(const Session& s);
  // (Re)allocates `box` to hold at least `bytes`, with head room so a growing mesh does not reallocate each step.
  void ensure(VkBufferBox& box, VkDeviceSize bytes, const char* name);

  VkContext& ctx_;
  std::unique_ptr<ComputePipeline> digest_pass_;
  VkBufferBox points_, tri_v_, tri_seg_;      // cpu backend only: the uploaded host mesh
  VkBufferBox tri_angle_, edges_, stats_, partials_, markers_;
  uint32_t edge_capacity_ = 0;
  DrawSource source_;
  MeshDigest digest_;
};

}  // namespace gdmr
