#include "backend_select.h"

namespace gdmr {

namespace {
// What "auto" tries, fastest first. A GPU backend whose factory finds no usable device returns nullptr and auto
// moves on, so the CPU reference is always the last resort.
const std::vector<std::string> kAutoOrder = {"cpu"};
}  // namespace

const std::vector<std::string>& backend_names() {
  static const std::vector<std::string> names = {"cpu", "vulkan", "cuda", "auto"};
  return names;
}

std::unique_ptr<Backend> make_backend(const std::string& name, std::string& why_not) {
  why_not.clear();
  if (name == "cpu") return make_cpu_backend();
  if (name == "vulkan" || name == "cuda") {
    why_not = "backend " + name + " is not built/available yet (use --backend cpu)";
    return nullptr;
  }
  if (name == "auto") {
    std::string reasons;
    for (const std::string& candidate : kAutoOrder) {
      std::string why;
      if (auto b = make_backend(candidate, why)) return b;
      reasons += (reasons.empty() ? "" : "; ") + why;
    }
    why_not = "no backend is available: " + reasons;
    return nullptr;
  }
  why_not = "unknown backend '" + name + "' (choose cpu, vulkan, cuda or auto)";
  return nullptr;
}

}  // namespace gdmr
