// Fixed-chunk parallel loops for the checker and the quality statistics. The items 0..n are cut into chunks of
// kCheckChunk (the cut does not depend on the thread count); each chunk's results go into its own slot and the
// caller merges the slots in chunk order, so the outcome is the same on 1 thread or 64, and the same as a serial
// loop wherever the merge is exact (messages, counts, minima and maxima; sums get one more rounding per chunk).
#pragma once
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace gdmr {

inline constexpr size_t kCheckChunk = size_t{1} << 16;

// Neumaier-compensated sum. Partial sums of chunks are combined by adding each chunk's sum and its correction.
struct CompensatedSum {
  double sum = 0, c = 0;
  void add(double x) {
    const double y = sum + x;
    c += std::fabs(sum) >= std::fabs(x) ? (sum - y) + x : (x - y) + sum;
    sum = y;
  }
  void add(const CompensatedSum& o) {
    add(o.sum);
    add(o.c);
  }
  double value() const { return sum + c; }
};

inline size_t num_chunks(size_t n) { return (n + kCheckChunk - 1) / kCheckChunk; }

// The worker count for a mesh of `triangles`: 1 below min_triangles (threads would cost more than they save on
// the many small meshes the tests check), else requested (0: the hardware's).
inline unsigned check_threads(unsigned requested, size_t triangles, size_t min_triangles) {
  if (triangles < min_triangles) return 1;
  if (requested == 0) requested = std::thread::hardware_concurrency();
  return std::max(1u, requested);
}

// Calls body(k, begin, end) once for every chunk k of [0, n), from up to `threads` threads (the calling one among
// them), and returns when all are done. body must write only what belongs to chunk k. The first exception a chunk
// throws is rethrown here once every thread has stopped. A thread that cannot be started leaves its share to the
// others.
template <class Body>
void for_each_chunk(size_t n, unsigned threads, Body&& body) {
  const size_t chunks = num_chunks(n);
  auto run = [&](size_t k) { body(k, k * kCheckChunk, std::min(n, (k + 1) * kCheckChunk)); };
  if (threads <= 1 || chunks <= 1) {
    for (size_t k = 0; k < chunks; ++k) run(k);
    return;
  }
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    while (!failed.load(std::memory_order_relaxed)) {
      const size_t k = next.fetch_add(1);
      if (k >= chunks) return;
      try {
        run(k);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  const size_t extra = std::min<size_t>(threads, chunks) - 1;
  pool.reserve(extra);
  for (size_t i = 0; i < extra; ++i) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // no more threads to be had: the ones running (and this one) take the rest
    }
  }
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace gdmr
