#include "api/backend_select.h"

#include <cstdio>
#include <filesystem>

#ifdef GDMR_HAVE_VULKAN
#include "backends/vulkan/vk_backend.h"
#include "backends/vulkan/vk_context.h"
#endif
#ifdef GDMR_HAVE_CUDA
#include "backends/cuda/cuda_backend.h"
#endif

namespace gdmr {

const std::vector<std::string>& backend_names() {
  static const std::vector<std::string> names = {"cpu", "vulkan", "cuda", "auto"};
  return names;
}

namespace {

std::unique_ptr<Backend> make_vulkan(const BackendRequest& req, bool hardware_only, std::string& why_not) {
#ifdef GDMR_HAVE_VULKAN
  try {
    VulkanBackendOptions vo;
    vo.device_index = req.device;
    vo.profile = req.profile;
    vo.memory_budget = req.memory_budget;
    std::unique_ptr<VulkanBackendApi> b = make_vulkan_backend(vo);
    if (hardware_only && b->context().is_cpu()) {
      why_not = "vulkan: only a CPU implementation (" + b->context().device_name() + ")";
      return nullptr;
    }
    return b;
  } catch (const std::exception& e) {
    why_not = std::string("vulkan: ") + e.what();
    return nullptr;
  }
#else
  why_not = "vulkan: this gdmr was built without the Vulkan backend (GDMR_WITH_VULKAN=OFF)";
  return nullptr;
#endif
}

std::unique_ptr<Backend> make_cuda(const BackendRequest& req, std::string& why_not) {
#ifdef GDMR_HAVE_CUDA
  try {
    CudaBackendOptions o;
    o.device = req.device;
    o.profile = req.profile;
    return make_cuda_backend_api(o);
  } catch (const std::exception& e) {
    why_not = std::string("cuda: ") + e.what();
    return nullptr;
  }
#else
  why_not = "cuda: this gdmr was built without the CUDA backend (no CUDA compiler, or GDMR_WITH_CUDA=OFF)";
  return nullptr;
#endif
}

// The GPU device nodes this machine has, found without loading any driver: on Linux every GPU a Vulkan or CUDA
// driver can use shows up as a DRM render node (/dev/dri/renderD*) or, for NVIDIA's driver (the CUDA backend's
// devices), /dev/nvidia<N>. Without either, `auto` takes the CPU backend at once (well under a millisecond)
// instead of paying the 0.5-1 s of loading the Vulkan drivers and the CUDA runtime to find none. Elsewhere (no
// /dev) both are assumed, and the drivers are asked.
struct GpuDeviceNodes {
  bool render = false, nvidia = false;
  bool any() const { return render || nvidia; }
};
GpuDeviceNodes gpu_device_nodes() {
  GpuDeviceNodes out;
#ifdef __linux__
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const char* dir : {"/dev/dri", "/dev"}) {
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string n = it->path().filename().string();
      out.render |= n.rfind("renderD", 0) == 0;
      out.nvidia |= n.size() > 6 && n.rfind("nvidia", 0) == 0 && n[6] >= '0' && n[6] <= '9';
    }
    ec.clear();
  }
#else
  out.render = out.nvidia = true;
#endif
  return out;
}

#ifdef GDMR_HAVE_VULKAN
// A usable hardware Vulkan device, asked of the loader without creating a device or compiling a pipeline.
bool has_hardware_vulkan_device() {
  for (const VkDeviceInfo& d : VkContext::list_devices())
    if (d.suitable && d.type != VK_PHYSICAL_DEVICE_TYPE_CPU) return true;
  return false;
}
#endif

}  // namespace

bool auto_may_use_gpu() { return gpu_device_nodes().any(); }

std::unique_ptr<Backend> make_backend(const BackendRequest& req, std::string& why_not) {
  why_not.clear();
  if (req.name == "cpu") return make_cpu_backend();
  if (req.name == "vulkan") return make_vulkan(req, false, why_not);
  if (req.name == "cuda") return make_cuda(req, why_not);
  if (req.name == "auto") {
    // A CPU Vulkan implementation (lavapipe) is never taken here: it is slower than the cpu backend.
    const GpuDeviceNodes nodes = gpu_device_nodes();
    if (!nodes.any()) return make_cpu_backend();
    std::string a, b;
    // CUDA first where it can run: on an NVIDIA card it is as fast as Vulkan or faster at every size measured
    // (H200 and H100 runs 14 and 16, docs/BENCHMARKS.md: about 3x at 1M triangles, 1.2-1.4x at 16M, 1.02-1.07x
    // from 64M) and the only one of the two that finishes 502M triangles there.
    const bool cuda_first = nodes.nvidia;
    if (cuda_first)
      if (auto c = make_cuda(req, b)) return c;
#ifdef GDMR_HAVE_VULKAN
    if (has_hardware_vulkan_device())
      if (auto v = make_vulkan(req, true, a)) return v;
#endif
    if (!cuda_first)
      if (auto c = make_cuda(req, b)) return c;
    return make_cpu_backend();
  }
  why_not = "unknown backend '" + req.name + "' (choose cpu, vulkan, cuda or auto)";
  return nullptr;
}

std::string backend_profile_text(const Backend& b) {
  std::string out;
#ifdef GDMR_HAVE_VULKAN
  if (auto* v = dynamic_cast<const VulkanBackendApi*>(&b)) {
    char line[160];
    for (const PassProfile& p : v->profile()) {
      std::snprintf(line, sizeof line, "  %-20s %10.3f ms  %8llu dispatches\n", p.name.c_str(), p.ms,
                    static_cast<unsigned long long>(p.dispatches));
      out += line;
    }
    std::snprintf(line, sizeof line, "  device memory held: %.1f MiB\n", v->device_bytes() / 1048576.0);
    out += line;
  }
#endif
#ifdef GDMR_HAVE_CUDA
  if (auto* c = dynamic_cast<const CudaBackendApi*>(&b)) {
    char line[160];
    for (const CudaPassProfile& p : c->profile()) {
      std::snprintf(line, sizeof line, "  %-20s %10.3f ms  %8llu launches\n", p.name.c_str(), p.ms,
                    static_cast<unsigned long long>(p.dispatches));
      out += line;
    }
    std::snprintf(line, sizeof line, "  device memory held: %.1f MiB\n", c->device_bytes() / 1048576.0);
    out += line;
  }
#endif
  return out;
}

std::string list_devices_text() {
#ifdef GDMR_HAVE_VULKAN
  std::string out;
  const auto devs = VkContext::list_devices();
  if (devs.empty()) return "no Vulkan loader or driver found\n";
  for (const VkDeviceInfo& d : devs) {
    out += std::to_string(d.index) + ": " + d.name + " (" + device_type_name(d.type) + ", " +
           std::to_string(d.device_local_bytes >> 20) + " MiB)" + (d.suitable ? "" : "  unusable: lacks " + d.missing) + "\n";
  }
  return out;
#else
  return "this gdmr was built without the Vulkan backend\n";
#endif
}

}  // namespace gdmr
