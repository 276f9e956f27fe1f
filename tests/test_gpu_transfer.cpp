// The host side of the chunked, overlapped mesh transfers both GPU hosts share (refine/gpu_host.h
// gpu_download_arrays / gpu_upload_arrays, gpu_size_mesh_arrays, gpu_parallel_memcpy), against a fake device
// whose buffers are host memory and whose copies complete at wait(): every byte lands where it belongs, whatever
// the chunk count against the slots, and no slot is reused before its copy was waited for.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include "refine/gpu_fetch_ahead.h"
#include "refine/gpu_host.h"

namespace gdmr {
namespace {

struct FakeStaging {
  std::vector<std::vector<uint8_t>>* device;
  uint64_t bytes;
  uint32_t nslots;
  std::vector<std::vector<uint8_t>> slot;
  struct Pending {
    bool active = false, download = false;
    uint32_t buffer = 0;
    uint64_t offset = 0, bytes = 0;
  };
  std::vector<Pending> pending;
  uint64_t copied = 0;

  FakeStaging(std::vector<std::vector<uint8_t>>& dev, uint64_t slot_bytes, uint32_t n)
      : device(&dev), bytes(slot_bytes), nslots(n), slot(n, std::vector<uint8_t>(slot_bytes, 0xEE)), pending(n) {}
  uint32_t slots() const { return nslots; }
  uint64_t slot_bytes() const { return bytes; }
  void* host(uint32_t s) {
    EXPECT_FALSE(pending[s].active) << "slot " << s << " touched before its copy was waited for";
    return slot[s].data();
  }
  void start(uint32_t s, uint32_t b, uint64_t off, uint64_t n, bool download) {
    ASSERT_FALSE(pending[s].active) << "slot " << s << " reused before its copy was waited for";
    ASSERT_LE(n, bytes);
    pending[s] = {true, download, b, off, n};
  }
  void start_download(uint32_t s, uint32_t b, uint64_t off, uint64_t n) { start(s, b, off, n, true); }
  void start_upload(uint32_t s, uint32_t b, uint64_t off, uint64_t n) { start(s, b, off, n, false); }
  void wait(uint32_t s) {
    Pending& p = pending[s];
    ASSERT_TRUE(p.active) << "wait on idle slot " << s;
    auto& d = (*device)[p.buffer];
    ASSERT_LE(p.offset + p.bytes, d.size());
    if (p.download) std::memcpy(slot[s].data(), d.data() + p.offset, p.bytes);
    else std::memcpy(d.data() + p.offset, slot[s].data(), p.bytes);
    copied += p.bytes;
    p.active = false;
  }
};

Mesh sample_mesh(uint32_t nv, uint32_t nt) {
  Mesh m;
  gpu_size_mesh_arrays(m, nv, nt, 4);
  EXPECT_EQ(m.num_vertices(), nv);
  EXPECT_EQ(m.num_triangles(), nt);
  for (uint32_t i = 0; i < nv; ++i) {
    m.points[i] = {i * 0.5, -1.0 * i};
    m.vert_kind[i] = i * 7u;
  }
  for (uint32_t i = 0; i < 3 * nt; ++i) {
    m.tri_v[i] = i;
    m.tri_n[i] = ~i;
    m.tri_seg[i] = i * 3u;
  }
  for (uint32_t t = 0; t < nt; ++t) m.tri_region[t] = t % 5;
  return m;
}

TEST(GpuTransfer, UploadThenDownloadRestoresEveryArray) {
  // Slot sizes that divide the arrays, that don't, and larger than all of them; 2 and 3 slots.
  for (const uint64_t slot_bytes : {uint64_t(4096), uint64_t(1000), uint64_t(64) << 20})
    for (const uint32_t nslots : {2u, 3u}) {
      const uint32_t nv = 20011, nt = 40009;
      Mesh src = sample_mesh(nv, nt);
      std::vector<std::vector<uint8_t>> device(GDMR_NUM_BUFFERS);
      for (const GpuArrayTransfer& a : gpu_mesh_arrays(src)) device[a.buffer].assign(a.bytes + 64, 0);
      FakeStaging st(device, slot_bytes, nslots);
      const std::vector<GpuArrayTransfer> up = gpu_mesh_arrays(src);
      gpu_upload_arrays(st, up, 3);
      for (uint32_t s = 0; s < nslots; ++s) EXPECT_FALSE(st.pending[s].active) << "upload left slot " << s << " pending";
      Mesh out;
      gpu_size_mesh_arrays(out, nv, nt, 3);
      const std::vector<GpuArrayTransfer> down = gpu_mesh_arrays(out);
      gpu_download_arrays(st, down, 3);
      for (uint32_t s = 0; s < nslots; ++s) EXPECT_FALSE(st.pending[s].active) << "download left slot " << s << " pending";
      const std::string what = "slot " + std::to_string(slot_bytes) + " x " + std::to_string(nslots);
      ASSERT_EQ(out.points.size(), src.points.size());
      EXPECT_EQ(std::memcmp(out.points.data(), src.points.data(), src.points.size() * sizeof(Vec2)), 0) << what;
      EXPECT_TRUE(out.vert_kind == src.vert_kind) << what;
      EXPECT_TRUE(out.tri_v == src.tri_v) << what;
      EXPECT_TRUE(out.tri_n == src.tri_n) << what;
      EXPECT_TRUE(out.tri_seg == src.tri_seg) << what;
      EXPECT_TRUE(out.tri_region == src.tri_region) << what;
      uint64_t total = 0;
      for (const GpuArrayTransfer& a : up) total += a.bytes;
      EXPECT_EQ(st.copied, 2 * total) << what;
    }
}

TEST(GpuTransfer, EmptyMeshAndParallelMemcpy) {
  std::vector<std::vector<uint8_t>> device(GDMR_NUM_BUFFERS);
  FakeStaging st(device, 4096, 2);
  Mesh empty;
  gpu_size_mesh_arrays(empty, 0, 0, 2);
  gpu_download_arrays(st, gpu_mesh_arrays(empty), 2);
  EXPECT_EQ(st.copied, 0u);
  // Sizes around the 4 MiB pieces, odd ones included.
  for (const size_t n : {size_t(0), size_t(13), size_t(4) << 20, (size_t(9) << 20) + 7}) {
    std::vector<uint8_t> a(n), b(n, 0);
    std::iota(a.begin(), a.end(), uint8_t(1));
    gpu_parallel_memcpy(b.data(), a.data(), n, 4);
    EXPECT_TRUE(a == b) << n << " bytes";
  }
}

// The fetch's arrays readied during the loop (refine/gpu_fetch_ahead.h): taken at the mesh's sizes when it fits
// the estimate, the download then filling them as it fills arrays the fetch sized itself; dropped, `out`
// untouched, when the mesh outgrew the estimate; nothing to take once taken or before a start.
TEST(GpuTransfer, FetchAheadArraysServeAMeshThatFits) {
  const uint32_t nv = 20011, nt = 40009;
  Mesh src = sample_mesh(nv, nt);
  std::vector<std::vector<uint8_t>> device(GDMR_NUM_BUFFERS);
  for (const GpuArrayTransfer& a : gpu_mesh_arrays(src)) device[a.buffer].assign(a.bytes + 64, 0);
  FakeStaging st(device, 4096, 3);
  gpu_upload_arrays(st, gpu_mesh_arrays(src), 3);

  GpuFetchAhead ahead;
  Mesh out;
  EXPECT_FALSE(ahead.take(out, nv, nt)) << "nothing started";
  ahead.start(nv + 100, nt + 1000, 3);
  ASSERT_TRUE(ahead.started());
  EXPECT_EQ(ahead.vertices(), nv + 100);
  EXPECT_EQ(ahead.triangles(), nt + 1000);
  ASSERT_TRUE(ahead.take(out, nv, nt));
  EXPECT_FALSE(ahead.started()) << "taken once";
  ASSERT_EQ(out.points.size(), nv);
  ASSERT_EQ(out.vert_kind.size(), nv);
  ASSERT_EQ(out.tri_v.size(), 3 * size_t(nt));
  ASSERT_EQ(out.tri_n.size(), 3 * size_t(nt));
  ASSERT_EQ(out.tri_seg.size(), 3 * size_t(nt));
  ASSERT_EQ(out.tri_region.size(), nt);
  EXPECT_GE(out.tri_v.capacity(), 3 * size_t(nt + 1000)) << "the readied storage itself, not a fresh one";
  gpu_download_arrays(st, gpu_mesh_arrays(out), 3);
  EXPECT_EQ(std::memcmp(out.points.data(), src.points.data(), src.points.size() * sizeof(Vec2)), 0);
  EXPECT_TRUE(out.vert_kind == src.vert_kind);
  EXPECT_TRUE(out.tri_v == src.tri_v);
  EXPECT_TRUE(out.tri_n == src.tri_n);
  EXPECT_TRUE(out.tri_seg == src.tri_seg);
  EXPECT_TRUE(out.tri_region == src.tri_region);

#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  // Paused (as started), the job waits before its first piece; resumed, it finishes.
  ahead.start(nv, nt, 2);
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_FALSE(ahead.ready()) << "a paused job went on";
  ahead.resume();
  for (int k = 0; k < 500 && !ahead.ready(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_TRUE(ahead.ready()) << "a resumed job did not finish";
  ahead.pause();
  Mesh resumed;
  EXPECT_TRUE(ahead.take(resumed, nv, nt));
  EXPECT_EQ(resumed.num_triangles(), nt);
#endif
  // Outgrown: dropped, the mesh as it was.
  Mesh kept = sample_mesh(10, 20);
  ahead.start(nv, nt, 2);
  EXPECT_FALSE(ahead.take(kept, nv, nt + 1));
  EXPECT_FALSE(ahead.started());
  EXPECT_EQ(kept.num_triangles(), 20u);
  EXPECT_EQ(kept.num_vertices(), 10u);
  // Started and dropped (a new load), or replaced by a second start: nothing left running or to take.
  ahead.start(nv, nt, 2);
  ahead.start(nv / 2, nt / 2, 2);
  EXPECT_EQ(ahead.triangles(), nt / 2);
  ahead.drop();
  EXPECT_FALSE(ahead.take(kept, 1, 1));
}

TEST(GpuTransfer, ScratchBuffersAreNotPreserved) {
  for (uint32_t b : {GDMR_BUF_POINTS, GDMR_BUF_VERT_KIND, GDMR_BUF_TRI_V, GDMR_BUF_TRI_N, GDMR_BUF_TRI_SEG,
                     GDMR_BUF_TRI_REGION})
    EXPECT_TRUE(gpu_buffer_preserved(b, 0)) << kGpuBuffers[b].name;
  for (uint32_t b : {GDMR_BUF_CANDS, GDMR_BUF_FOOTPRINT, GDMR_BUF_EDGE_CLAIM, GDMR_BUF_TRI_MARK, GDMR_BUF_FORWARD,
                     GDMR_BUF_FLIP_CLAIM, GDMR_BUF_WINNERS, GDMR_BUF_WORK_OUT, GDMR_BUF_WORK_FLAG, GDMR_BUF_MIS_CLAIM,
                     GDMR_BUF_WIN_AT, GDMR_BUF_SCAN})
    EXPECT_FALSE(gpu_buffer_preserved(b, 0)) << kGpuBuffers[b].name;
  EXPECT_FALSE(gpu_buffer_preserved(GDMR_BUF_WORK_IN, 0));
  EXPECT_TRUE(gpu_buffer_preserved(GDMR_BUF_WORK_IN, 5));  // flips pending: the list being read
}

}  // namespace
}  // namespace gdmr
