#include "backends/cuda/cuda_buffer.h"

#include <cuda_runtime_api.h>

#include <stdexcept>
#include <utility>

#include "backends/cuda/cuda_check.h"
#include "core/error.h"

namespace gdmr {
namespace {

void* allocate(size_t bytes, const std::string& name) {
  void* p = nullptr;
  const cudaError_t err = cudaMalloc(&p, bytes ? bytes : 1);
  if (err != cudaSuccess) {
    (void)cudaGetLastError();  // an allocation failure is not sticky: clear it so later calls don't report it
    // Out of device memory is a resource limit, as in the Vulkan backend: the run stops with the mesh so far.
    if (err == cudaErrorMemoryAllocation)
      throw LimitError("CUDA device out of memory: cudaMalloc of " + std::to_string(bytes) + " bytes for " + name +
                       " failed");
    throw CudaError("cudaMalloc of " + std::to_string(bytes) + " bytes for " + name, err);
  }
  return p;
}

}  // namespace

CudaBuffer::CudaBuffer(size_t bytes, std::string name) : name_(std::move(name)) {
  ptr_ = allocate(bytes, name_);
  bytes_ = bytes;
  fill_zero();
}

CudaBuffer::~CudaBuffer() { release(); }

CudaBuffer::CudaBuffer(CudaBuffer&& o) noexcept
    : ptr_(std::exchange(o.ptr_, nullptr)), bytes_(std::exchange(o.bytes_, 0)), name_(std::move(o.name_)) {}

CudaBuffer& CudaBuffer::operator=(CudaBuffer&& o) noexcept {
  if (this != &o) {
    release();
    ptr_ = std::exchange(o.ptr_, nullptr);
    bytes_ = std::exchange(o.bytes_, 0);
    name_ = std::move(o.name_);
  }
  return *this;
}

void CudaBuffer::release() noexcept {
  if (ptr_) (void)cudaFree(ptr_);  // no throwing from destructors; a failed free leaks, nothing worse
  ptr_ = nullptr;
  bytes_ = 0;
}

void CudaBuffer::grow(size_t bytes, bool keep) {
  if (bytes <= bytes_) return;
  if (!keep) {
    const size_t old = bytes_;
    release();
    try {
      ptr_ = allocate(bytes, name_);
      bytes_ = bytes;
    } catch (...) {
      ptr_ = allocate(old, name_);  // what was just freed
      bytes_ = old;
      fill_zero();
      throw;
    }
    fill_zero();
    return;
  }
  void* bigger = allocate(bytes, name_);
  // The legacy default stream orders this copy after every kernel already launched on it.
  cudaError_t err = bytes_ ? cudaMemcpy(bigger, ptr_, bytes_, cudaMemcpyDeviceToDevice) : cudaSuccess;
  if (err == cudaSuccess) err = cudaMemset(static_cast<char*>(bigger) + bytes_, 0, bytes - bytes_);
  if (err != cudaSuccess) {
    (void)cudaFree(bigger);
    throw CudaError("growing " + name_, err);
  }
  release();
  ptr_ = bigger;
  bytes_ = bytes;
}

void CudaBuffer::fill_zero() {
  if (bytes_) GDMR_CUDA_CHECK(cudaMemset(ptr_, 0, bytes_));
}

void CudaBuffer::upload_bytes(const void* src, size_t bytes, size_t offset) {
  if (offset + bytes > bytes_) throw std::logic_error("CudaBuffer " + name_ + ": upload past the end");
  if (bytes) GDMR_CUDA_CHECK(cudaMemcpy(static_cast<char*>(ptr_) + offset, src, bytes, cudaMemcpyHostToDevice));
}

void CudaBuffer::download_bytes(void* dst, size_t bytes, size_t offset) const {
  if (offset + bytes > bytes_) throw std::logic_error("CudaBuffer " + name_ + ": download past the end");
  if (bytes) GDMR_CUDA_CHECK(cudaMemcpy(dst, static_cast<const char*>(ptr_) + offset, bytes, cudaMemcpyDeviceToHost));
}

}  // namespace gdmr
