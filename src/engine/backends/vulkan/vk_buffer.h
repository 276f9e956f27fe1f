// GPU buffers of the compute backend. Shaders reach every buffer through its 64-bit device address
// (GL_EXT_buffer_reference), never through a descriptor binding, so an array is limited by GPU memory and the
// device's largest allocation, not by maxStorageBufferRange (128 MiB on lavapipe).
//
// Transfers go through the context's one host-visible staging buffer in chunks, each chunk a submit that waits:
// simple and bounded in host memory; bulk uploads happen once per run, so overlap is not worth the complexity.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "../../core/error.h"

namespace gdmr {

class VkContext;

// The device (or, for staging, the host) ran out of memory. A LimitError: the run hit a resource limit, the
// input is fine.
class GpuMemoryError : public LimitError {
 public:
  using LimitError::LimitError;
};

// Host-visible, persistently mapped buffer used by VkBufferBox for uploads and downloads.
class StagingBuffer {
 public:
  static constexpr VkDeviceSize kDefaultBytes = VkDeviceSize(32) << 20;
  explicit StagingBuffer(VkContext& ctx, VkDeviceSize bytes = kDefaultBytes);
  ~StagingBuffer();
  StagingBuffer(const StagingBuffer&) = delete;
  StagingBuffer& operator=(const StagingBuffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  void* mapped() const { return mapped_; }
  void flush();       // host writes -> device (no-op on coherent memory)
  void invalidate();  // device writes -> host (no-op on coherent memory)

 private:
  VkContext& ctx_;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
  bool coherent_ = true;
};

// A device-local storage buffer owned RAII-style. Usage: storage, transfer src/dst, shader device address,
// indirect (dispatch_indirect arguments) and vertex/index (so the viewer can draw mesh arrays directly).
// Sizes are rounded up to a multiple of 16 bytes. New contents are undefined until written.
class VkBufferBox {
 public:
  VkBufferBox() = default;
  // `name` appears in out-of-memory messages ("GPU memory exhausted allocating 96 MiB for tri_v").
  VkBufferBox(VkContext& ctx, VkDeviceSize bytes, std::string name);
  ~VkBufferBox();
  VkBufferBox(VkBufferBox&& o) noexcept;
  VkBufferBox& operator=(VkBufferBox&& o) noexcept;
  VkBufferBox(const VkBufferBox&) = delete;
  VkBufferBox& operator=(const VkBufferBox&) = delete;

  bool valid() const { return buffer_ != VK_NULL_HANDLE; }
  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  // Changes when grow() reallocates: re-read it (and re-push it) after every grow.
  VkDeviceAddress device_address() const { return address_; }
  const std::string& name() const { return name_; }

  // Blocking copies between host memory and [offset, offset + bytes) of this buffer; throw std::out_of_range
  // past the end. Safe to call between submits (each waits for the GPU).
  void upload_bytes(const void* src, VkDeviceSize bytes, VkDeviceSize offset = 0);
  void download_bytes(void* dst, VkDeviceSize bytes, VkDeviceSize offset = 0) const;

  template <class T>
  void upload(std::span<const T> data, VkDeviceSize offset = 0) {
    upload_bytes(data.data(), data.size_bytes(), offset);
  }
  template <class T, class A>
  void upload(const std::vector<T, A>& data, VkDeviceSize offset = 0) {
    upload(std::span<const T>(data), offset);
  }
  template <class T>
  void download(std::span<T> out, VkDeviceSize offset = 0) const {
    download_bytes(out.data(), out.size_bytes(), offset);
  }
  template <class T>
  void download(std::vector<T>& out, VkDeviceSize offset = 0) const {  // fills out.size() elements
    download(std::span<T>(out), offset);
  }

  // Sets every 32-bit word of the buffer to `value` (blocking).
  void fill(uint32_t value);

  // Reallocates to at least `new_bytes`, copying the old contents on the device; the new tail is zero. No-op when
  // already large enough. The handle and device address change.
  void grow(VkDeviceSize new_bytes);

 private:
  void release();

  VkContext* ctx_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  VkDeviceAddress address_ = 0;
  std::string name_;
};

}  // namespace gdmr
