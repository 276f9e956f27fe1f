#include "mesh_gpu_view.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <span>
#include <vector>

#include "backends/vulkan/vk_backend.h"
#include "backends/vulkan/vk_context.h"
#include "digest_comp.spv.h"
#include "session.h"

namespace gdmr {

namespace {

// Mirrors the push constants of shaders/digest.comp.
struct DigestParams {
  uint64_t points, tri_v, tri_seg;
  uint64_t tri_angle, edges, stats, partials;
  uint32_t num_triangles, edge_capacity, base, pad;
};
static_assert(sizeof(DigestParams) == 72);

// The stats buffer, word by word (STAT_* in digest.comp).
constexpr uint32_t kStatEdgeCount = 1, kStatMinAngle = 4, kStatHist = 8;
constexpr uint32_t kStatWords = kStatHist + kAngleBins;
constexpr uint32_t kGroup = 256;            // local_size_x of digest.comp
constexpr uint32_t kMaxGroupsPerDispatch = 65535;  // the smallest maxComputeWorkGroupCount[0] Vulkan allows

using Clock = std::chrono::steady_clock;

}  // namespace

MeshGpuView::MeshGpuView(VkContext& ctx) : ctx_(ctx) {
  digest_pass_ = std::make_unique<ComputePipeline>(
      ctx_, std::span<const uint32_t>(gdmr_viewer_digest_comp, std::size(gdmr_viewer_digest_comp)),
      static_cast<uint32_t>(sizeof(DigestParams)), "viewer digest");
  stats_ = VkBufferBox(ctx_, kStatWords * 4, "viewer stats");
}

MeshGpuView::~MeshGpuView() = default;

void MeshGpuView::ensure(VkBufferBox& box, VkDeviceSize bytes, const char* name) {
  bytes = std::max<VkDeviceSize>(bytes, 16);
  if (box.valid() && box.size() >= bytes) return;
  box = VkBufferBox();  // free first: two copies of a big array may not fit
  box = VkBufferBox(ctx_, bytes + bytes / 2, name);  // contents are rewritten, so no copy on growth
}

void MeshGpuView::refresh(const Session& s) {
  const auto t0 = Clock::now();
  source_ = {};
  if (!s.loaded()) {
    digest_ = {};
    return;
  }
  const uint32_t nt = s.num_triangles();
  VkDeviceAddress points, tri_v, tri_seg;
  if (const VulkanBackendApi* vk = s.vulkan()) {
    // The engine's own buffers, valid until its next pass: exactly what the frames until the next step draw.
    points = vk->buffer_address(GDMR_BUF_POINTS);
    tri_v = vk->buffer_address(GDMR_BUF_TRI_V);
    tri_seg = vk->buffer_address(GDMR_BUF_TRI_SEG);
  } else {
    upload_host_mesh(s);
    points = points_.device_address();
    tri_v = tri_v_.device_address();
    tri_seg = tri_seg_.device_address();
  }
  run_digest(points, tri_v, tri_seg, nt);
  upload_markers(s);
  source_.valid = true;
  source_.points = points;
  source_.tri_v = tri_v;
  source_.tri_angle = tri_angle_.device_address();
  source_.edges = edges_.device_address();
  source_.edge_draw = stats_.handle();
  source_.num_triangles = nt;
  source_.markers = markers_.valid() ? markers_.device_address() : 0;
  digest_.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
}

void MeshGpuView::upload_host_mesh(const Session& s) {
  const Mesh& m = s.host_mesh();
  ensure(points_, m.points.size() * sizeof(Vec2), "viewer points");
  ensure(tri_v_, m.tri_v.size() * 4, "viewer tri_v");
  ensure(tri_seg_, m.tri_seg.size() * 4, "viewer tri_seg");
  if (!m.points.empty()) points_.upload(m.points);
  if (!m.tri_v.empty()) tri_v_.upload(m.tri_v);
  if (!m.tri_seg.empty()) tri_seg_.upload(m.tri_seg);
}

void MeshGpuView::run_digest(VkDeviceAddress points, VkDeviceAddress tri_v, VkDeviceAddress tri_seg, uint32_t nt) {
  const uint32_t groups = (nt + kGroup - 1) / kGroup;
  ensure(tri_angle_, VkDeviceSize(nt) * 4, "viewer tri_angle");
  ensure(partials_, VkDeviceSize(groups) * 4, "viewer partials");
  if (edge_capacity_ == 0) edge_capacity_ = 4096;
  ensure(edges_, VkDeviceSize(edge_capacity_) * 8, "viewer edges");
  edge_capacity_ = static_cast<uint32_t>(std::min<VkDeviceSize>(edges_.size() / 8, UINT32_MAX));

  uint32_t stats[kStatWords];
  for (int attempt = 0; attempt < 2; ++attempt) {
    uint32_t init[kStatWords] = {};
    init[0] = 6;  // vertexCount of the segment draw: one quad per edge
    const float inf = INFINITY;
    std::memcpy(&init[kStatMinAngle], &inf, 4);
    ctx_.submit_and_wait([&](VkCommandBuffer cmd) {
      full_barrier(cmd);
      vkCmdUpdateBuffer(cmd, stats_.handle(), 0, sizeof init, init);
      full_barrier(cmd);
      for (uint32_t g = 0; g < groups; g += kMaxGroupsPerDispatch) {
        DigestParams p{points, tri_v, tri_seg, tri_angle_.device_address(), edges_.device_address(),
                       stats_.device_address(), partials_.device_address(), nt, edge_capacity_, g * kGroup, 0};
        digest_pass_->push(cmd, p);
        digest_pass_->dispatch(cmd, std::min(kMaxGroupsPerDispatch, groups - g));
      }
      full_barrier(cmd);
    });
    stats_.download_bytes(stats, sizeof stats);
    if (stats[kStatEdgeCount] <= edge_capacity_) break;
    // More subsegment edges than room: grow and run again (the count itself is exact either way).
    ensure(edges_, VkDeviceSize(stats[kStatEdgeCount]) * 8, "viewer edges");
    edge_capacity_ = static_cast<uint32_t>(std::min<VkDeviceSize>(edges_.size() / 8, UINT32_MAX));
  }

  digest_.triangles = nt;
  digest_.segment_edges = stats[kStatEdgeCount];
  std::memcpy(&digest_.min_angle_deg, &stats[kStatMinAngle], 4);
  for (uint32_t b = 0; b < kAngleBins; ++b) digest_.histogram[b] = stats[kStatHist + b];
  std::vector<float> partials(groups);
  if (groups) partials_.download(partials);
  double sum = 0;
  for (float f : partials) sum += f;
  digest_.mean_quality = nt ? sum / nt : 0;
}

void MeshGpuView::upload_markers(const Session& s) {
  digest_.candidates = digest_.winners = digest_.split_candidates = digest_.split_winners = 0;
  source_.num_markers = 0;
  if (!s.last_step_inserted()) return;  // no iteration ran: the Refiner's winners would not match its candidates
  const CandidateSet& set = s.refiner().last_candidates();
  const std::vector<uint32_t>& winners = s.refiner().last_winners();
  std::vector<uint8_t> won(set.cands.size(), 0);
  for (uint32_t w : winners)
    if (w < won.size()) won[w] = 1;
  // Losers first, winners after, so winners are drawn on top.
  std::vector<Marker> markers;
  markers.reserve(set.cands.size());
  for (int pass = 0; pass < 2; ++pass)
    for (size_t i = 0; i < set.cands.size(); ++i) {
      if (won[i] != pass) continue;
      const Candidate& c = set.cands[i];
      Marker m;
      m.x = c.point.x;
      m.y = c.point.y;
      m.flags = (c.kind == GDMR_CAND_CIRCUMCENTER ? kMarkerCircumcenter : 0) | (pass ? kMarkerWinner : 0);
      markers.push_back(m);
      const bool split = c.kind == GDMR_CAND_SPLIT_SEGMENT;
      digest_.split_candidates += split;
      digest_.split_winners += split && pass;
      digest_.winners += pass;
    }
  digest_.candidates = static_cast<uint32_t>(markers.size());
  if (markers.empty()) return;
  ensure(markers_, markers.size() * sizeof(Marker), "viewer markers");
  markers_.upload(markers);
  source_.num_markers = static_cast<uint32_t>(markers.size());
}

}  // namespace gdmr
