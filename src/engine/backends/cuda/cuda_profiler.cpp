#include "backends/cuda/cuda_profiler.h"

#include "backends/cuda/cuda_check.h"

namespace gdmr {

CudaProfiler::~CudaProfiler() {
  for (Slot& s : slots_) {
    if (s.start) (void)cudaEventDestroy(s.start);
    if (s.stop) (void)cudaEventDestroy(s.stop);
  }
}

void CudaProfiler::begin(const char* name) {
  if (used_ == slots_.size()) {
    Slot s;
    GDMR_CUDA_CHECK(cudaEventCreate(&s.start));
    GDMR_CUDA_CHECK(cudaEventCreate(&s.stop));
    slots_.push_back(s);
  }
  slots_[used_].name = name;
  GDMR_CUDA_CHECK(cudaEventRecord(slots_[used_].start, nullptr));
}

void CudaProfiler::end() {
  GDMR_CUDA_CHECK(cudaEventRecord(slots_[used_].stop, nullptr));
  ++used_;
}

void CudaProfiler::collect(PassProfiles& into) {
  for (size_t i = 0; i < used_; ++i) {
    const Slot& s = slots_[i];
    GDMR_CUDA_CHECK(cudaEventSynchronize(s.stop));
    float ms = 0;
    GDMR_CUDA_CHECK(cudaEventElapsedTime(&ms, s.start, s.stop));
    into.add(s.name, ms, 1);
  }
  used_ = 0;
}

}  // namespace gdmr
