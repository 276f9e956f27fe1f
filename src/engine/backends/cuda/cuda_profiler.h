// Per-kernel GPU time from CUDA events: a start and a stop event around every profiled launch, read after the
// host has synchronised anyway (the counters download after each pass), so profiling adds no stalls of its own.
#pragma once
#include <map>
#include <string>
#include <vector>

#include <cuda_runtime_api.h>

#include "cuda_backend.h"

namespace gdmr {

class CudaProfiler {
 public:
  CudaProfiler() = default;
  ~CudaProfiler();
  CudaProfiler(const CudaProfiler&) = delete;
  CudaProfiler& operator=(const CudaProfiler&) = delete;

  void begin(const char* name);  // records the start event of the next launch
  void end();                    // records its stop event
  // Adds the elapsed time of every launch recorded since the last collect() to `into` (waits for their stop events).
  void collect(PassProfiles& into);

 private:
  struct Slot {
    cudaEvent_t start = nullptr, stop = nullptr;
    const char* name = "";
  };
  std::vector<Slot> slots_;  // reused: events are created once
  size_t used_ = 0;
};

}  // namespace gdmr
