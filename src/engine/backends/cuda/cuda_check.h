// Turning CUDA runtime errors into exceptions with the call that failed and the runtime's own words.
#pragma once
#include <stdexcept>
#include <string>

#include <cuda_runtime_api.h>

namespace gdmr {

class CudaError : public std::runtime_error {
 public:
  CudaError(const std::string& what, cudaError_t code)
      : std::runtime_error(what + ": " + cudaGetErrorString(code) + " (" + cudaGetErrorName(code) + ")"), code_(code) {}
  cudaError_t code() const { return code_; }

 private:
  cudaError_t code_;
};

inline void cuda_check(cudaError_t err, const char* what) {
  if (err != cudaSuccess) throw CudaError(what, err);
}

}  // namespace gdmr

// GDMR_CUDA_CHECK(cudaMemcpy(...)): throws CudaError naming the call.
#define GDMR_CUDA_CHECK(call) ::gdmr::cuda_check((call), #call)
