// The fetch's host arrays, readied while the device refines (used by refine/gpu_backend_flow.h).
//
// A large fetch spent a third of its time before the first byte moved: sizing the host arrays (their first touch:
// a page fault and a zero fill per page, 288 ms of the fetch's 640 at 109M triangles on an H100, run 16) and
// pinning the staging slots (64-94 ms). Both depend only on the mesh's size, and where an area bound holds
// everywhere that size is known before the first batch (refine/size_estimate.h), while the host has nothing to
// do but wait for the device. So from the first batch on the flow sizes the arrays here, on a background thread,
// and pins the slots on the host's thread during a batch long enough to hide it. The fetch then only copies.
// (Pinning CUDA's slots on the background thread instead cost the loop 0.07 s at 109M triangles, H100 run 24: the
// runtime serialises it with the host thread's calls.)
//
// The background prefault must not hold up the loop. Faulting pages in holds the process's memory-map lock, and
// every allocation the host makes between batches (cudaMalloc, cudaFree: the pools' growth) waits for it: run
// free, even in 2 MiB pieces on 4 threads, it took the loop's buffer growth from 13 to 190 ms at 109M triangles
// (H100, run 19), as much as it saved the fetch. So the job runs only while the flow says the host is waiting for
// the device (resume() as a batch is submitted, pause() when its wait is over), a piece at a time.
#pragma once
#include <condition_variable>
#include <future>
#include <memory>
#include <mutex>

#include "gpu_host.h"

namespace gdmr {

// GDMR_FETCH_AHEAD=0 turns the readying off (the benchmarks' and tests' comparison); on by default.
inline bool gpu_fetch_ahead_enabled() {
  const char* e = std::getenv("GDMR_FETCH_AHEAD");
  return !(e && e[0] == '0' && e[1] == '\0');
}

// The flow pins the fetch's staging slots in the first batch after one that took at least this long (50 ms;
// GDMR_FETCH_AHEAD_AFTER_MS sets it: the tests' small meshes have no batch that long on a GPU).
inline double gpu_fetch_ahead_after_seconds() {
  const char* e = std::getenv("GDMR_FETCH_AHEAD_AFTER_MS");
  return e && *e ? std::strtod(e, nullptr) / 1e3 : 0.05;
}

// The six mesh arrays the fetch writes, sized and faulted in on a background thread for a mesh of up to `nv`
// vertices and `nt` triangles (an estimate), while resumed. take() hands them to the fetch when the mesh fits,
// else drops them.
class GpuFetchAhead {
 public:
  static constexpr unsigned kThreads = 4;
  static constexpr uintptr_t kPiece = uintptr_t(2) << 20;  // one huge page: a short hold of the lock

  GpuFetchAhead() = default;
  GpuFetchAhead(const GpuFetchAhead&) = delete;
  GpuFetchAhead& operator=(const GpuFetchAhead&) = delete;
  ~GpuFetchAhead() { drop(); }

  // Starts sizing the arrays (gpu_size_mesh_arrays, on `threads` threads besides the caller's, which returns at
  // once), paused. A second start before take() or drop() replaces the first.
  void start(uint32_t nv, uint32_t nt, unsigned threads = kThreads) {
    drop();
    nv_ = nv;
    nt_ = nt;
    gate_ = std::make_shared<Gate>();
    job_ = std::async(std::launch::async, [nv, nt, threads, gate = gate_] {
      Mesh m;
      gpu_size_mesh_arrays(m, nv, nt, threads, kPiece, [&gate] { gate->pass(); });
      return m;
    });
  }
  bool started() const { return job_.valid(); }
  // The job has finished (arrays sized, or failed).
  bool ready() const { return job_.valid() && job_.wait_for(std::chrono::seconds(0)) == std::future_status::ready; }
  uint32_t vertices() const { return nv_; }
  uint32_t triangles() const { return nt_; }
  // The job may work (the host is waiting for the device) / must stop after its current piece.
  void resume() {
    if (gate_) gate_->set(true);
  }
  void pause() {
    if (gate_) gate_->set(false);
  }

  // Lets the job finish and waits for it; when the arrays hold `nv` vertices and `nt` triangles, moves them into
  // `out` at exactly those sizes (elements uninitialised, pages already faulted in) and returns true. Otherwise
  // (the mesh outgrew the estimate, or sizing failed: out of memory) drops them, leaves `out` as it was and
  // returns false: the fetch sizes its arrays itself.
  bool take(Mesh& out, uint32_t nv, uint32_t nt) {
    if (!job_.valid()) return false;
    resume();
    Mesh m;
    try {
      m = job_.get();
    } catch (const std::exception&) {
      return false;
    }
    if (nv > nv_ || nt > nt_) return false;
    gpu_resize_mesh_arrays(m, nv, nt);  // shrinking: sets the sizes, keeps the storage
    out.points.swap(m.points);
    out.vert_kind.swap(m.vert_kind);
    out.tri_v.swap(m.tri_v);
    out.tri_n.swap(m.tri_n);
    out.tri_seg.swap(m.tri_seg);
    out.tri_region.swap(m.tri_region);
    return true;
  }
  // Lets a running job finish, waits for it and frees what it made.
  void drop() noexcept {
    if (!job_.valid()) return;
    resume();
    try {
      (void)job_.get();
    } catch (...) {
    }
  }

 private:
  // Open or shut; the job's threads pass it before each piece.
  struct Gate {
    std::mutex m;
    std::condition_variable cv;
    bool open = false;
    void set(bool o) {
      {
        std::lock_guard<std::mutex> lock(m);
        open = o;
      }
      if (o) cv.notify_all();
    }
    void pass() {
      std::unique_lock<std::mutex> lock(m);
      cv.wait(lock, [this] { return open; });
    }
  };
  std::future<Mesh> job_;
  std::shared_ptr<Gate> gate_;
  uint32_t nv_ = 0, nt_ = 0;
};

}  // namespace gdmr
