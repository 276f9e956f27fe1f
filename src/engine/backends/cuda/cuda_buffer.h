// One device allocation that can grow: cudaMalloc a larger block, copy the old contents device to device, zero the
// tail (stamp buffers rely on never seeing stale epochs), free the old block. Move-only.
#pragma once
#include <cstddef>
#include <span>
#include <string>

namespace gdmr {

class CudaBuffer {
 public:
  CudaBuffer() = default;
  CudaBuffer(size_t bytes, std::string name);  // zero-filled
  ~CudaBuffer();
  CudaBuffer(CudaBuffer&& o) noexcept;
  CudaBuffer& operator=(CudaBuffer&& o) noexcept;
  CudaBuffer(const CudaBuffer&) = delete;
  CudaBuffer& operator=(const CudaBuffer&) = delete;

  void* data() const { return ptr_; }
  size_t size() const { return bytes_; }
  // Grows to exactly `bytes` when smaller, keeping the contents (keep = false: scratch, freed first and the new
  // block zero-filled, so the old and the new are never held together); throws LimitError when the device is out
  // of memory, leaving this buffer as it was (scratch: of its old size, zero-filled).
  void grow(size_t bytes, bool keep = true);
  void fill_zero();

  void upload_bytes(const void* src, size_t bytes, size_t offset = 0);
  void download_bytes(void* dst, size_t bytes, size_t offset = 0) const;
  template <class T>
  void upload(std::span<const T> v) { upload_bytes(v.data(), v.size_bytes()); }
  template <class T>
  void download(std::span<T> v) const { download_bytes(v.data(), v.size_bytes()); }

 private:
  void release() noexcept;
  void* ptr_ = nullptr;
  size_t bytes_ = 0;
  std::string name_;
};

}  // namespace gdmr
