// Buffer growth and the mesh's upload and fetch at bus speed, shared by the Vulkan and CUDA hosts (part of
// refine/gpu_host.h, which includes it).
#pragma once
#include "gpu_host.h"

namespace gdmr {

// ---- Buffer growth, shared by both hosts ----

// Whether growing buffer `b` must keep its contents. The mesh arrays must; every other growable buffer is scratch
// at every point where the hosts grow it (candidate pools and winner records are rewritten by the pass that asked
// for more, the stamp buffers compare with the current epoch only, so a zero-filled one reads as "never", the
// claims are cleared before a resident batch reads them), and the work list being read (`WORK_IN`) is live only
// while flips are pending (`work_count` > 0). A scratch buffer is reallocated fresh and zero-filled: no copy, and
// the old one goes first, so growth never holds both.
inline bool gpu_buffer_preserved(uint32_t b, uint32_t work_count) {
  switch (b) {
    case GDMR_BUF_POINTS:
    case GDMR_BUF_VERT_KIND:
    case GDMR_BUF_TRI_V:
    case GDMR_BUF_TRI_N:
    case GDMR_BUF_TRI_SEG:
    case GDMR_BUF_TRI_REGION:
    case GDMR_BUF_SEGMENTS:
    case GDMR_BUF_SEG_FLAGS:
    case GDMR_BUF_REGIONS:
    case GDMR_BUF_SIZING:
    case GDMR_BUF_COUNTERS:
    case GDMR_BUF_LOOP: return true;
    case GDMR_BUF_WORK_IN: return work_count > 0;
    default: return false;
  }
}

// ---- Moving the mesh between host and device at bus speed, shared by both hosts ----
//
// A naive fetch (std::vector::resize, then one blocking copy per array from pageable memory) spends most of its
// time in the first touch of the fresh host pages (a page fault and the zero fill per 4 KiB, on one thread) and in
// the driver's own bounce buffer. Here the arrays are sized on several threads at once (with transparent huge
// pages asked for), and the copies go in chunks through a few pinned / host-visible staging slots: while the
// device fills one slot, host threads copy the one before into place. No per-element conversion: the host arrays
// are the device layout.

// One mesh array and the device buffer it comes from or goes to.
struct GpuArrayTransfer {
  uint32_t buffer;
  void* host;
  uint64_t bytes;
};

// The per-vertex and per-triangle arrays of `m` (the ones that grow with the mesh), GDMR_BUF_* order.
inline std::vector<GpuArrayTransfer> gpu_mesh_arrays(Mesh& m) {
  return {{GDMR_BUF_POINTS, m.points.data(), m.points.size() * sizeof(Vec2)},
          {GDMR_BUF_VERT_KIND, m.vert_kind.data(), m.vert_kind.size() * 4},
          {GDMR_BUF_TRI_V, m.tri_v.data(), m.tri_v.size() * 4},
          {GDMR_BUF_TRI_N, m.tri_n.data(), m.tri_n.size() * 4},
          {GDMR_BUF_TRI_SEG, m.tri_seg.data(), m.tri_seg.size() * 4},
          {GDMR_BUF_TRI_REGION, m.tri_region.data(), m.tri_region.size() * 4}};
}

// Below this many bytes a mesh moves with the plain blocking copies (setting up the slots would cost more than
// it saves). GDMR_STAGED_TRANSFER_MIN overrides it (the tests set 0 to send small meshes through the slots).
inline uint64_t gpu_staged_transfer_min_bytes() {
  const char* e = std::getenv("GDMR_STAGED_TRANSFER_MIN");
  return e && *e ? std::strtoull(e, nullptr, 10) : uint64_t(16) << 20;
}

// The staging slots' size for transfers of `total` bytes: an eighth of it, 4 to 64 MiB (GDMR_STAGED_SLOT_BYTES
// sets it, for the tests: small slots make small meshes take many chunks).
inline uint64_t gpu_staging_slot_bytes(uint64_t total) {
  if (const char* e = std::getenv("GDMR_STAGED_SLOT_BYTES"); e && *e)
    return std::max<uint64_t>(256, std::strtoull(e, nullptr, 10) & ~uint64_t(255));
  const uint64_t mib = uint64_t(1) << 20;
  return std::clamp<uint64_t>((total / 8 + mib - 1) & ~(mib - 1), 4 * mib, 64 * mib);
}

// Host threads for the copies and the first touch (memory bandwidth saturates well before every core of a big
// host). GDMR_TRANSFER_THREADS sets it, for the benchmarks that look for the best count.
inline unsigned gpu_transfer_threads() {
  if (const char* e = std::getenv("GDMR_TRANSFER_THREADS"); e && *e) return std::clamp(std::atoi(e), 1, 64);
  return std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
}

// Calls f(i) for every i in [0, n), on up to `threads` threads (the calling one among them); rethrows the first
// exception once all have stopped.
template <class F>
void gpu_parallel_for(size_t n, unsigned threads, F&& f) {
  threads = static_cast<unsigned>(std::min<size_t>(threads, n));
  if (threads <= 1) {
    for (size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex m;
  auto work = [&] {
    for (size_t i; (i = next.fetch_add(1)) < n;) try {
        f(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
      }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) try {
      pool.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // the others do its share
    }
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

// memcpy of a large block on up to `threads` threads (pieces of at least 4 MiB).
inline void gpu_parallel_memcpy(void* dst, const void* src, size_t bytes, unsigned threads) {
  constexpr size_t kPiece = size_t(4) << 20;
  const size_t pieces = std::max<size_t>(1, std::min<size_t>(threads, bytes / kPiece));
  const size_t step = (bytes / pieces + 63) & ~size_t(63);
  gpu_parallel_for(pieces, threads, [&](size_t k) {
    const size_t begin = k * step, end = std::min(bytes, begin + step);
    if (begin < end) std::memcpy(static_cast<char*>(dst) + begin, static_cast<const char*>(src) + begin, end - begin);
  });
}

// Fresh storage for `n` elements of `v`, its old contents dropped (the download overwrites all of it), with
// transparent huge pages asked for where the kernel offers them (one 2 MiB fault instead of 512 small ones).
// Returns the storage's byte range for gpu_prefault.
template <class T, class A>
std::pair<char*, size_t> gpu_fresh_storage(std::vector<T, A>& v, size_t n) {
  std::vector<T, A>().swap(v);
  v.reserve(n);
  char* p = reinterpret_cast<char*>(v.data());
#ifdef __linux__
  constexpr uintptr_t kHuge = uintptr_t(2) << 20;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + n * sizeof(T)) & ~(kHuge - 1);
  if (end > begin) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
  return {p, n * sizeof(T)};
}

// Faults in the pages of [p, p + bytes) (allocated, not yet touched) from up to `threads` threads, in pieces of
// `piece` bytes: the kernel's page faults and zeroing, all of the first touch, then run in parallel, ahead of the
// copies. Each piece holds the process's memory-map lock (shared) while it is faulted in, and a thread that maps
// memory (cudaMalloc, vkAllocateMemory, pinning) waits for it: work running beside the prefault wants small pieces
// (GpuFetchAhead). Where the kernel lacks MADV_POPULATE_WRITE (Linux < 5.14) this does nothing and the copies out
// of the slots (on as many threads) fault the pages in.
// `gate`, where given, is called before each piece (it may block: GpuFetchAhead's pause).
inline void gpu_prefault(std::span<const std::pair<char*, size_t>> ranges, unsigned threads,
                         uintptr_t piece = uintptr_t(64) << 20, const std::function<void()>& gate = {}) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  constexpr uintptr_t kPage = 4096;
  const uintptr_t kPiece = std::max<uintptr_t>(piece, kPage) & ~(kPage - 1);
  struct Piece {
    uintptr_t begin, end;
  };
  std::vector<Piece> pieces;
  for (const auto& [p, bytes] : ranges) {
    const uintptr_t begin = (reinterpret_cast<uintptr_t>(p) + kPage - 1) & ~(kPage - 1);
    const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + bytes) & ~(kPage - 1);
    for (uintptr_t b = begin; b < end; b += kPiece) pieces.push_back({b, std::min(end, b + kPiece)});
  }
  gpu_parallel_for(pieces.size(), threads, [&](size_t k) {
    if (gate) gate();
    (void)madvise(reinterpret_cast<void*>(pieces[k].begin), pieces[k].end - pieces[k].begin, MADV_POPULATE_WRITE);
  });
#else
  (void)ranges;
  (void)threads;
  (void)piece;
  (void)gate;
#endif
}

// Sets the sizes of the six arrays the fetch writes to `nv` vertices and `nt` triangles (the mesh arrays'
// allocator leaves new elements of plain types uninitialised; shrinking keeps the storage).
inline void gpu_resize_mesh_arrays(Mesh& m, uint32_t nv, uint32_t nt) {
  const size_t n3 = 3 * size_t(nt);
  m.tri_v.resize(n3);
  m.tri_n.resize(n3);
  m.tri_seg.resize(n3);
  m.points.resize(nv);
  m.tri_region.resize(nt);
  m.vert_kind.resize(nv);
}

// Sizes the fetch's host arrays for `nv` vertices and `nt` triangles: fresh storage for all six, its pages
// faulted in on `threads` threads. The resizes then only set the sizes: the mesh arrays' allocator leaves the
// elements uninitialised (core/no_init_allocator.h), since the download overwrites all of them.
inline void gpu_size_mesh_arrays(Mesh& out, uint32_t nv, uint32_t nt, unsigned threads,
                                 uintptr_t piece = uintptr_t(64) << 20, const std::function<void()>& gate = {}) {
  const size_t n3 = 3 * size_t(nt);
  const std::pair<char*, size_t> ranges[] = {
      gpu_fresh_storage(out.tri_v, n3),   gpu_fresh_storage(out.tri_n, n3),   gpu_fresh_storage(out.tri_seg, n3),
      gpu_fresh_storage(out.points, nv),  gpu_fresh_storage(out.tri_region, nt), gpu_fresh_storage(out.vert_kind, nv)};
  gpu_prefault(ranges, threads, piece, gate);
  gpu_resize_mesh_arrays(out, nv, nt);
}

// The bytes of those arrays for a mesh of `nv` vertices and `nt` triangles (their device buffers' element sizes).
inline uint64_t gpu_mesh_bytes(uint64_t nv, uint64_t nt) {
  uint64_t total = 0;
  for (uint32_t b : {GDMR_BUF_POINTS, GDMR_BUF_VERT_KIND, GDMR_BUF_TRI_V, GDMR_BUF_TRI_N, GDMR_BUF_TRI_SEG, GDMR_BUF_TRI_REGION})
    total += kGpuBuffers[b].bytes * (kGpuBuffers[b].per == GpuPer::kVertex ? nv : nt);
  return total;
}

inline uint64_t gpu_transfer_bytes(std::span<const GpuArrayTransfer> arrays) {
  uint64_t total = 0;
  for (const GpuArrayTransfer& a : arrays) total += a.bytes;
  return total;
}

// The chunked, overlapped copies, for either host's staging `X`, which provides: slots() (at least 2),
// slot_bytes(), host(slot) (its mapped / pinned memory), start_download(slot, buffer, offset, bytes) (queues a copy
// of [offset, offset + bytes) of the device buffer into the slot), start_upload(slot, buffer, offset, bytes) (the
// reverse, from what the host wrote into the slot) and wait(slot) (until the slot's copy is done). The chunks
// are issued in order from the calling thread; the host-side copies of a chunk run on `threads` threads while the
// device works on the chunks after it.
struct GpuChunk {
  uint32_t buffer;
  char* host;
  uint64_t offset, bytes;
};
inline std::vector<GpuChunk> gpu_chunks(std::span<const GpuArrayTransfer> arrays, uint64_t chunk) {
  std::vector<GpuChunk> out;
  for (const GpuArrayTransfer& a : arrays)
    for (uint64_t off = 0; off < a.bytes; off += chunk)
      out.push_back({a.buffer, static_cast<char*>(a.host) + off, off, std::min(chunk, a.bytes - off)});
  return out;
}
// `time(name, t0)` (a host's profile record; by default nothing) learns where a download's time goes: waiting for
// the device's copies into the slots, and copying out of them.
struct GpuNoTimer {
  void operator()(const char*, std::chrono::steady_clock::time_point) const {}
};
template <class X, class Timer = GpuNoTimer>
void gpu_download_arrays(X& x, std::span<const GpuArrayTransfer> arrays, unsigned threads, Timer&& time = {}) {
  const std::vector<GpuChunk> chunks = gpu_chunks(arrays, x.slot_bytes());
  const size_t slots = x.slots();
  auto drain = [&](size_t j) {  // chunk j: wait for its slot and copy it into place
    const uint32_t s = static_cast<uint32_t>(j % slots);
    const auto t0 = std::chrono::steady_clock::now();
    x.wait(s);
    time("host: fetch, of which waiting for the device's copies", t0);
    const auto t1 = std::chrono::steady_clock::now();
    gpu_parallel_memcpy(chunks[j].host, x.host(s), chunks[j].bytes, threads);
    time("host: fetch, of which copying out of the slots", t1);
  };
  for (size_t i = 0; i < chunks.size(); ++i) {
    if (i >= slots) drain(i - slots);
    x.start_download(static_cast<uint32_t>(i % slots), chunks[i].buffer, chunks[i].offset, chunks[i].bytes);
  }
  for (size_t j = chunks.size() > slots ? chunks.size() - slots : 0; j < chunks.size(); ++j) drain(j);
}
template <class X>
void gpu_upload_arrays(X& x, std::span<const GpuArrayTransfer> arrays, unsigned threads) {
  const std::vector<GpuChunk> chunks = gpu_chunks(arrays, x.slot_bytes());
  const uint32_t slots = x.slots();
  for (size_t i = 0; i < chunks.size(); ++i) {
    const uint32_t s = static_cast<uint32_t>(i % slots);
    if (i >= slots) x.wait(s);  // the slot's previous upload is done: it may be overwritten
    gpu_parallel_memcpy(x.host(s), chunks[i].host, chunks[i].bytes, threads);
    x.start_upload(s, chunks[i].buffer, chunks[i].offset, chunks[i].bytes);
  }
  for (size_t i = chunks.size() > slots ? chunks.size() - slots : 0; i < chunks.size(); ++i)
    x.wait(static_cast<uint32_t>(i % slots));
}

// The mesh's upload and fetch for either host: `slots(total)` returns its staging slots (see above), prepared for
// `total` bytes; `plain(array)` is its blocking copy of one array, for meshes below gpu_staged_transfer_min_bytes().
template <class Slots, class Plain>
void gpu_upload_mesh(Mesh& mesh, Slots&& slots, Plain&& plain) {
  const std::vector<GpuArrayTransfer> arrays = gpu_mesh_arrays(mesh);
  const uint64_t total = gpu_transfer_bytes(arrays);
  if (total == 0 || total < gpu_staged_transfer_min_bytes()) {
    for (const GpuArrayTransfer& a : arrays) plain(a);
    return;
  }
  gpu_upload_arrays(slots(total), arrays, gpu_transfer_threads());
}
// The fetch also sizes the host arrays (on several threads) for `nv` vertices and `nt` triangles, or takes the
// ones `ready` made during the loop (`ready` returns true when it has put them in `out` at those sizes).
// With `time`, as gpu_download_arrays, plus the sizing.
template <class Ready, class Slots, class Plain, class Timer = GpuNoTimer>
void gpu_fetch_mesh(Mesh& out, uint32_t nv, uint32_t nt, Ready&& ready, Slots&& slots, Plain&& plain, Timer&& time = {}) {
  const unsigned threads = gpu_transfer_threads();
  const auto t0 = std::chrono::steady_clock::now();
  if (ready(out, nv, nt)) {
    time("host: fetch, of which waiting for the host arrays readied during the loop", t0);
  } else {
    gpu_size_mesh_arrays(out, nv, nt, threads);
    time("host: fetch, of which sizing the host arrays", t0);
  }
  const std::vector<GpuArrayTransfer> arrays = gpu_mesh_arrays(out);
  const uint64_t total = gpu_transfer_bytes(arrays);
  if (total == 0 || total < gpu_staged_transfer_min_bytes()) {
    for (const GpuArrayTransfer& a : arrays) plain(a);
    return;
  }
  const auto t1 = std::chrono::steady_clock::now();
  auto& staging = slots(total);
  time("host: fetch, of which preparing the staging slots", t1);
  gpu_download_arrays(staging, arrays, threads, time);
}

// Grows every per-vertex and per-triangle buffer of either host for `vertices` and `triangles` (b.ensure(buffer,
// bytes, exact) grows one: to exactly that with `exact`, the resident loop's sized reservations; else by at least
// 1.5x, amortising the host-driven passes' growth one iteration at a time).
template <class B>
void gpu_reserve(B& b, uint32_t vertices, uint32_t triangles, bool exact = false) {
  if (triangles > GDMR_MAX_TRIANGLES) throw LimitError("mesh would exceed the 2^30 triangles an edge reference can address");
  for (uint32_t k = 0; k < GDMR_NUM_BUFFERS; ++k) {
    if (kGpuBuffers[k].per == GpuPer::kVertex) b.ensure(k, kGpuBuffers[k].bytes * uint64_t(vertices), exact);
    if (kGpuBuffers[k].per == GpuPer::kTriangle) b.ensure(k, kGpuBuffers[k].bytes * uint64_t(triangles), exact);
  }
}

}  // namespace gdmr
