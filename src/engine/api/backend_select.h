// Which refinement backend a name ("cpu", "vulkan", "cuda", "auto") means, and the one place a backend is created,
// for the CLI (--backend) and the API (MeshOptions::backend) alike.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "../core/mesh.h"
#include "../core/refine_options.h"
#include "../refine/backend.h"

namespace gdmr {

struct BackendRequest {
  std::string name = "auto";  // cpu, vulkan, cuda or auto
  int device = -1;            // --device N (Vulkan: index in `gdmr --list-devices`; CUDA: device ordinal)
  bool profile = false;       // --profile: GPU timestamps per pass
  uint64_t memory_budget = 0; // --gpu-memory MIB, in bytes (Vulkan); 0: no limit
};

// The names --backend accepts.
const std::vector<std::string>& backend_names();

// Whether `auto` should look for a GPU at all: false when the machine has no GPU device node (Linux: no
// /dev/dri/renderD*, no /dev/nvidia<N>), decided without loading any driver.
bool auto_may_use_gpu();

// Below this many expected triangles (refine/size_estimate.h estimate_refined_size) `auto` takes the cpu
// backend: the GPU's start (driver, device, pipelines) and per-iteration latency cost more than the serial run
// (docs/BENCHMARKS.md, "Where auto switches to the GPU"; measured on an H100, the CLI end to end: cpu faster at
// 101k triangles, the GPU at 420k).
inline constexpr uint64_t kAutoGpuMinTriangles = 200000;

// Creates the requested backend. "auto" takes CUDA where an NVIDIA device can run it (faster than or level with
// Vulkan there at every size measured), else a hardware GPU through Vulkan, else the serial CPU reference (a CPU
// Vulkan implementation such as lavapipe is skipped by auto, but used when asked for by name). auto decides
// without loading any driver when the machine has no GPU device node (Linux: no /dev/dri/renderD*, no
// /dev/nvidia<N>), in well under a millisecond; otherwise it tries CUDA where an NVIDIA node exists, then asks the
// Vulkan loader for a hardware device before creating one. Returns nullptr with the reason in why_not when the
// named backend cannot be had.
std::unique_ptr<Backend> make_backend(const BackendRequest& req, std::string& why_not);

// Per-pass GPU times of a backend that records them (empty otherwise), as "name ms dispatches" lines.
std::string backend_profile_text(const Backend& b);

// `gdmr --list-devices`: every Vulkan device with whether gdmr can use it.
std::string list_devices_text();

}  // namespace gdmr
