// The fetch's host arrays, readied while the device refines (used by refine/gpu_backend_flow.h).
//
// A large fetch spent a third of its time before the first byte moved: sizing the host arrays (their first touch:
// a page fault and a zero fill per page, 288 ms of the fetch's 640 at 109M triangles on an H100, run 16) and
// pinning the staging slots (64-94 ms). Both depend only on the mesh's size, and where an area bound holds
// everywhere that size is known before the first batch (refine/size_estimate.h), while the host has nothing to
// do but wait for the device. So the flow prepares the slots between the first batch's submit and its wait, then
// starts the arrays here, on a background thread; the fetch then only copies.
//
// The background prefault must not hold up the loop: faulting pages in holds the memory-map lock that every
// allocation on the main thread (cudaMalloc, pinning) waits for. In 64 MiB pieces on 8 threads, started before
// the slots were pinned, it cost the loop what it saved the fetch (H100 run 17: 1.43 -> 1.79 s of loop at 109M
// triangles for 0.54 -> 0.20 s of fetch). Hence the order above, 2 MiB pieces (one huge page: a short hold) and
// fewer threads: the loop gives it a second or more at the sizes it serves.
#pragma once
#include <future>

#include "gpu_host.h"

namespace gdmr {

// GDMR_FETCH_AHEAD=0 turns the readying off (the benchmarks' and tests' comparison); on by default.
inline bool gpu_fetch_ahead_enabled() {
  const char* e = std::getenv("GDMR_FETCH_AHEAD");
  return !(e && e[0] == '0' && e[1] == '\0');
}

// The six mesh arrays the fetch writes, sized and faulted in on a background thread for a mesh of up to `nv`
// vertices and `nt` triangles (an estimate). take() hands them to the fetch when the mesh fits, else drops them.
class GpuFetchAhead {
 public:
  GpuFetchAhead() = default;
  GpuFetchAhead(const GpuFetchAhead&) = delete;
  GpuFetchAhead& operator=(const GpuFetchAhead&) = delete;
  ~GpuFetchAhead() { drop(); }

  static constexpr unsigned kThreads = 4;
  static constexpr uintptr_t kPiece = uintptr_t(2) << 20;

  // Starts sizing the arrays (gpu_size_mesh_arrays, on `threads` threads besides the caller's, which returns at
  // once). A second start before take() or drop() replaces the first.
  void start(uint32_t nv, uint32_t nt, unsigned threads = kThreads) {
    drop();
    nv_ = nv;
    nt_ = nt;
    job_ = std::async(std::launch::async, [nv, nt, threads] {
      Mesh m;
      gpu_size_mesh_arrays(m, nv, nt, threads, kPiece);
      return m;
    });
  }
  bool started() const { return job_.valid(); }
  uint32_t vertices() const { return nv_; }
  uint32_t triangles() const { return nt_; }

  // Waits for the arrays; when they hold `nv` vertices and `nt` triangles, moves them into `out` at exactly those
  // sizes (elements uninitialised, pages already faulted in) and returns true. Otherwise (the mesh outgrew the
  // estimate, or sizing failed: out of memory) drops them, leaves `out` as it was and returns false: the fetch
  // sizes its arrays itself.
  bool take(Mesh& out, uint32_t nv, uint32_t nt) {
    if (!job_.valid()) return false;
    Mesh m;
    try {
      m = job_.get();
    } catch (const std::exception&) {
      return false;
    }
    if (nv > nv_ || nt > nt_) return false;
    const size_t n3 = 3 * size_t(nt);
    m.points.resize(nv);  // shrinking: sets the size, keeps the storage
    m.vert_kind.resize(nv);
    m.tri_v.resize(n3);
    m.tri_n.resize(n3);
    m.tri_seg.resize(n3);
    m.tri_region.resize(nt);
    out.points.swap(m.points);
    out.vert_kind.swap(m.vert_kind);
    out.tri_v.swap(m.tri_v);
    out.tri_n.swap(m.tri_n);
    out.tri_seg.swap(m.tri_seg);
    out.tri_region.swap(m.tri_region);
    return true;
  }
  // Waits for a running job and frees what it made.
  void drop() noexcept {
    if (!job_.valid()) return;
    try {
      (void)job_.get();
    } catch (...) {
    }
  }

 private:
  std::future<Mesh> job_;
  uint32_t nv_ = 0, nt_ = 0;
};

}  // namespace gdmr
