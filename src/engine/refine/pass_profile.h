// Time per GPU pass (and per host step of a GPU backend), for --profile and bench_backends: the one table both GPU
// backends fill, by name, and hand out longest first.
#pragma once
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace gdmr {

struct PassProfile {
  std::string name;
  double ms = 0;
  uint64_t dispatches = 0;
};

class PassProfiles {
 public:
  void add(const std::string& name, double ms, uint64_t dispatches) {
    PassProfile& p = by_name_[name];
    p.name = name;
    p.ms += ms;
    p.dispatches += dispatches;
  }
  // Host-side time since t0 (the resident loop's waits, buffer growth, the fetch), listed beside the passes.
  void add_host_time(const char* name, std::chrono::steady_clock::time_point t0) {
    add(name, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(), 1);
  }
  std::vector<PassProfile> longest_first() const {
    std::vector<PassProfile> out;
    for (const auto& [name, p] : by_name_) out.push_back(p);
    std::sort(out.begin(), out.end(), [](const PassProfile& a, const PassProfile& b) { return a.ms > b.ms; });
    return out;
  }

 private:
  std::map<std::string, PassProfile> by_name_;
};

}  // namespace gdmr
