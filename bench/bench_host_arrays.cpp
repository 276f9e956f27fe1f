// The first step of a GPU backend's fetch on its own, no GPU needed: sizing the six host arrays of a mesh of
// TRIANGLES triangles (TRIANGLES / 2 vertices), either the old way (six std::vector::resize one after another) or
// with gpu_size_mesh_arrays (refine/gpu_host.h: fresh storage, huge pages asked for, pages faulted in on THREADS
// threads, no zero fill). Each repetition frees the mesh of the one before. docs/BENCHMARKS.md, issue 17.
//
//   bench_host_arrays TRIANGLES old|new [THREADS] [REPETITIONS]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "refine/gpu_host.h"

using namespace gdmr;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_host_arrays TRIANGLES old|new [THREADS] [REPETITIONS]\n");
    return 2;
  }
  const uint32_t nt = static_cast<uint32_t>(std::strtoul(argv[1], nullptr, 10)), nv = nt / 2;
  const bool old = std::string(argv[2]) == "old";
  const unsigned threads = argc > 3 ? static_cast<unsigned>(std::atoi(argv[3])) : gpu_transfer_threads();
  const int reps = argc > 4 ? std::atoi(argv[4]) : 4;
  for (int rep = 0; rep < reps; ++rep) {
    Mesh m;
    const auto t0 = std::chrono::steady_clock::now();
    if (old) {
      m.resize_vertices(nv);
      m.resize_triangles(nt);
    } else {
      gpu_size_mesh_arrays(m, nv, nt, threads);
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    uint64_t bytes = 0;
    for (const GpuArrayTransfer& a : gpu_mesh_arrays(m)) bytes += a.bytes;
    std::printf("%s, %u threads, repetition %d: %.3f s for %.2f GB (%.2f GB/s)\n", old ? "old" : "new",
                old ? 1u : threads, rep, s, bytes / 1e9, bytes / 1e9 / s);
  }
  return 0;
}
