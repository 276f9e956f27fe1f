// What the resident-loop tests share (tests/test_resident_loop.cpp, tests/test_resident_memory.cpp): the GPU
// backends of this build, the assets' inputs and initial triangulations built once, the serial reference of a case
// computed once (device MIS pass by pass on the cpu backend), the cases, and the comparisons that say where a run
// first differs from its reference.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "backend_params.h"
#include "check/checker.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "refine/driver.h"
#include "refine/gpu_host.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr::resident_test {

// The GPU backends of this build (their tests skip on a machine without the device).
inline std::vector<std::string> gpu_backends() {
  std::vector<std::string> b;
  for (const std::string& name : test_backends())
    if (name != "cpu") b.push_back(name);
  return b;
}

inline Pslg load(const std::string& name) {
  Pslg p = read_pslg(std::string(GDMR_ASSETS_DIR) + "/" + name + ".poly");
  std::vector<std::string> warnings;
  validate_pslg(p, warnings);
  return p;
}

// The input and initial triangulation of an asset, built once per test binary.
struct Input {
  Pslg pslg;
  InitialTriangulation init;
};
inline const Input& input(const std::string& asset) {
  static std::map<std::string, Input> cache;
  auto it = cache.find(asset);
  if (it == cache.end()) {
    Input in;
    in.pslg = load(asset);
    in.init = triangulate(in.pslg, {});
    it = cache.emplace(asset, std::move(in)).first;
  }
  return it->second;
}

// -q<deg> [-a<area>] with the device MIS and the resident loop (the defaults of both resident switches).
inline RefineOptions device_mis(double min_angle_deg, double max_area = -1) {
  RefineOptions o;
  o.quality = true;
  o.min_angle_deg = min_angle_deg;
  o.max_area = max_area;
  o.device_mis = true;
  o.resident = true;
  return o;
}

struct Outcome {
  Mesh mesh;
  RefineReport report;
  uint32_t steps = 0;  // Refiner::step() calls (each runs at most one resident batch)
};

// Refines the asset's initial mesh on `backend`, one step() at a time (counting them), then run() to deliver.
inline Outcome refine(const std::string& backend, const std::string& asset, const RefineOptions& opt) {
  Outcome r;
  r.mesh = input(asset).init.mesh;
  BackendHandle b = make_test_backend(backend);
  if (!b) throw std::runtime_error("backend " + backend + " has no usable device here");
  Refiner refiner(*b, r.mesh, opt);
  do ++r.steps;
  while (refiner.step());
  r.report = refiner.run();
  return r;
}

// The serial reference of a case (device MIS pass by pass on the cpu backend), computed once per test binary.
inline const Outcome& reference(const std::string& key, const std::string& asset, const RefineOptions& opt) {
  static std::map<std::string, Outcome> cache;
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, refine("cpu", asset, opt)).first;
  return it->second;
}

// "" when equal, else the first differing element (bitwise for the coordinates: -0 and 0 differ, as they would
// in the files).
template <class T>
inline std::string first_difference(const char* what, const MeshArray<T>& ref, const MeshArray<T>& got) {
  std::ostringstream s;
  if (ref.size() != got.size()) {
    s << what << ": " << got.size() << " elements, the reference has " << ref.size() << "; ";
  }
  const size_t n = std::min(ref.size(), got.size());
  for (size_t i = 0; i < n; ++i) {
    if (std::memcmp(&ref[i], &got[i], sizeof(T)) == 0) continue;
    s << what << "[" << i << "] differs";
    if constexpr (std::is_same_v<T, Vec2>)
      s.precision(17), s << ": (" << got[i].x << ", " << got[i].y << ") vs the reference's (" << ref[i].x << ", "
                         << ref[i].y << ")";
    else
      s << ": " << got[i] << " vs the reference's " << ref[i];
    return s.str();
  }
  return s.str();
}

// Every array of the refined mesh, bit for bit.
inline void expect_same_mesh(const Mesh& ref, const Mesh& got, const std::string& what) {
  for (const std::string& d :
       {first_difference("points", ref.points, got.points), first_difference("vert_kind", ref.vert_kind, got.vert_kind),
        first_difference("tri_v", ref.tri_v, got.tri_v), first_difference("tri_n", ref.tri_n, got.tri_n),
        first_difference("tri_seg", ref.tri_seg, got.tri_seg),
        first_difference("tri_region", ref.tri_region, got.tri_region)})
    EXPECT_EQ(d, "") << what;
}

inline std::string describe(const IterationStats& it) {
  std::ostringstream s;
  s << (it.segment_phase ? "segment phase" : "triangle phase") << ", " << it.candidates << " candidates, "
    << it.winners << " winners, " << it.triangles << " triangles, " << it.poor << " poor, " << it.flips << " flips";
  return s.str();
}

// "" when both runs took the same iterations (phase, candidates, winners, triangles, poor; flips too when asked:
// the serial reference flips edge by edge, so only the GPU runs of one backend count their flips alike), else the
// first that differs.
inline std::string first_iteration_difference(const RefineReport& ref, const RefineReport& got, bool flips = false) {
  const size_t n = std::min(ref.per_iteration.size(), got.per_iteration.size());
  for (size_t k = 0; k < n; ++k) {
    const IterationStats &a = ref.per_iteration[k], &b = got.per_iteration[k];
    const bool same = a.segment_phase == b.segment_phase && a.candidates == b.candidates && a.winners == b.winners &&
                      a.triangles == b.triangles && a.poor == b.poor && (!flips || a.flips == b.flips) &&
                      std::abs(a.worst_ratio - b.worst_ratio) <= 1e-6 * a.worst_ratio;
    if (!same)
      return "iteration " + std::to_string(k) + ": " + describe(b) + "; the reference: " + describe(a);
  }
  if (ref.per_iteration.size() != got.per_iteration.size())
    return std::to_string(got.per_iteration.size()) + " iterations recorded, the reference " +
           std::to_string(ref.per_iteration.size());
  return "";
}

// The report's outcome: stop, message, counts, final census.
inline void expect_same_outcome(const RefineReport& ref, const RefineReport& got, const std::string& what) {
  EXPECT_EQ(got.stop, ref.stop) << what << ": " << to_string(got.stop) << " vs " << to_string(ref.stop);
  EXPECT_EQ(got.stop_message, ref.stop_message) << what;
  EXPECT_EQ(got.iterations, ref.iterations) << what;
  EXPECT_EQ(got.steiner_points, ref.steiner_points) << what;
  EXPECT_EQ(got.exempt_triangles, ref.exempt_triangles) << what;
  EXPECT_EQ(got.final.triangles, ref.final.triangles) << what;
  EXPECT_EQ(got.final.poor, ref.final.poor) << what;
  EXPECT_EQ(got.final.exempt, ref.final.exempt) << what;
  EXPECT_NEAR(got.final.mean_quality, ref.final.mean_quality, 1e-6) << what;  // GPU: a 2^-24 fixed-point sum
  EXPECT_EQ(first_iteration_difference(ref, got), "") << what;
}

// Every iteration ran where the mode says, and the resident loop took at least one submit per batch.
inline void expect_mode(const Outcome& r, bool resident, const std::string& what) {
  for (const IterationStats& it : r.report.per_iteration)
    ASSERT_EQ(it.resident, resident) << what << ": iteration " << it.iteration;
  if (resident) {
    // Every step but the last ran a batch; the last ran one unless the iteration cap ended it first.
    EXPECT_GE(r.report.resident_submits, r.steps - 1) << what;
  } else {
    EXPECT_EQ(r.report.resident_submits, 0u) << what;
  }
}

inline std::string label(const RefineOptions& o, uint32_t batch) {
  return (o.resident ? "resident, batch " + std::to_string(batch) : std::string("passes"));
}

// The cases every GPU backend must refine as the reference does (tests/test_resident_loop.cpp, section 1).
struct Case {
  const char* name;
  const char* asset;
  RefineOptions opt;
};

inline Case with_y(Case c) {
  c.opt.no_boundary_steiner = 1;
  return c;
}

// Sizes for lavapipe (compute shaders on the CPU): -a0.5 would give Lake Superior 251 000 triangles (about 50 s
// here for the four GPU runs); -a20 gives 6 900 in 28 iterations. The caps below still use -a0.5 (they stop early).
inline const Case kCases[] = {
    {"lake_superior_coarse_q30_a20", "lake_superior_coarse", device_mis(30, 20)},
    {"square_holes_q30_a0002", "square_holes", device_mis(30, 0.0002)},  // 6 900 triangles, 22 iterations
    // -Y: the splits the boundary would need are forbidden, so poor triangles next to it stay (18 of them) and
    // iterations flip long chains; some need more than the 10 flip rounds an iteration records (GDMR_HALT_FLIPS).
    with_y({"guitar_q30_Y", "guitar", device_mis(30)}),
    // Small input angles: the exemption, concentric shells, and a convergence message about both.
    {"small_angles_q30", "small_angles", device_mis(30)},
};

}  // namespace gdmr::resident_test
