// How long `--backend auto` (and the API's default backend) takes to decide, and what a whole small run costs
// with it, next to --backend cpu: on a machine without a GPU auto must not pay for probing drivers (it used to
// cost 0.5-1 s per run, 300x the meshing time of a small input). Prints one line per measurement:
//   bench_backend_auto [runs]      (default 20 runs; median and worst)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "api/gdmr.h"

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

void report(const char* what, std::vector<double> ms, const std::string& chosen) {
  std::sort(ms.begin(), ms.end());
  std::printf("%-34s %-28s median %8.3f ms  worst %8.3f ms  (%zu runs)\n", what, chosen.c_str(), ms[ms.size() / 2],
              ms.back(), ms.size());
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 20;
  for (const char* name : {"auto", "cpu"}) {
    std::vector<double> ms;
    std::string chosen;
    for (int i = 0; i < runs; ++i) {
      gdmr::BackendRequest req;
      req.name = name;
      std::string why;
      const auto t = Clock::now();
      auto b = gdmr::make_backend(req, why);
      ms.push_back(ms_since(t));
      chosen = b ? b->name() : "unavailable: " + why;
    }
    report((std::string("make_backend(\"") + name + "\")").c_str(), ms, chosen);
  }
  // A whole small run through the API's defaults (backend "auto"): key.poly at -q30.
  std::vector<double> ms;
  std::string chosen;
  for (int i = 0; i < runs; ++i) {
    const auto t = Clock::now();
    gdmr::MeshOptions opt;
    opt.min_angle_deg = 30;
    const gdmr::MeshResult r = gdmr::refine(gdmr::read_input(GDMR_ASSETS_DIR "/key.poly"), opt);
    ms.push_back(ms_since(t));
    chosen = r.stats.backend + ", " + std::to_string(r.mesh.num_triangles()) + " triangles";
  }
  report("refine(key.poly, -q30), defaults", ms, chosen);
  return 0;
}
