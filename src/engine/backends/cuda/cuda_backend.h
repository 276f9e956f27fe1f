// The CUDA backend: the refinement passes as CUDA kernels (cuda_passes.cu, one per shaders/*.comp) over
// device-resident SoA mesh buffers laid out as core/layout.h says; the host selects the independent sets (the
// paper's method, done by the driver). A peer of the Vulkan backend: same passes, same buffers, same decisions,
// so the same input gives the same mesh on cpu, vulkan and cuda. The mesh stays on the GPU from load() to fetch().
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "../../refine/backend.h"
#include "../../refine/pass_profile.h"

namespace gdmr {

struct CudaBackendOptions {
  int device = -1;       // -1: $GDMR_CUDA_DEVICE if set, else device 0
  bool profile = false;  // cudaEvent timing of every kernel launch (--profile)
};

// Cumulative GPU time of one kernel over a run (the Vulkan backend's PassProfile, field for field).
using CudaPassProfile = PassProfile;  // refine/pass_profile.h, as the Vulkan backend's

class CudaBackendApi : public Backend {
 public:
  // Kernels by total time, longest first; empty unless CudaBackendOptions::profile.
  virtual std::vector<CudaPassProfile> profile() const = 0;
  // Bytes of device memory held by the mesh and work buffers now.
  virtual uint64_t device_bytes() const = 0;
  // The most device memory the backend held at once since the last load (a growing buffer's old and new block
  // together included).
  virtual uint64_t peak_device_bytes() const = 0;
  // The device's name as the driver reports it, e.g. "NVIDIA H100 80GB HBM3".
  virtual std::string device_name() const = 0;
};

// Throws std::runtime_error("CUDA backend needs an NVIDIA GPU: <cuda error string>") when there is no usable CUDA
// device (no driver, no device, or none this build has code for).
std::unique_ptr<CudaBackendApi> make_cuda_backend_api(const CudaBackendOptions& opt = {});
std::unique_ptr<Backend> make_cuda_backend(int device = -1);

}  // namespace gdmr
