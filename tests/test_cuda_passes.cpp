// The CUDA backend against the serial reference: its predicates on hard (near-degenerate) queries, every pass on
// five intermediate meshes (tests/pass_compare.h: candidates, census, bit-identical insertion, the same
// triangulation after flips), and whole refinements checked by the independent checker with the CPU's triangle
// counts. Every test skips, saying why, where there is no NVIDIA GPU.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#if GDMR_HAVE_CUDA
#include "backends/cuda/cuda_backend.h"
#include "backends/cuda/cuda_predicate_eval.h"
#include "check/checker.h"
#include "core/predicates.h"
#include "pass_compare.h"
#endif

namespace gdmr {
namespace {

#if !GDMR_HAVE_CUDA

TEST(CudaBackend, NotBuilt) { GTEST_SKIP() << "built without the CUDA backend (no nvcc found, or GDMR_WITH_CUDA=OFF)"; }

#else

// One backend per test binary (load() resets it for every use); nullptr with the reason when there is no GPU.
// Never destroyed (vk_test_support.h says why).
CudaBackendApi* shared_cuda_backend(std::string* why) {
  static CudaBackendApi* backend = nullptr;
  static std::string failure;
  static bool tried = false;
  if (!tried) {
    tried = true;
    try {
      backend = make_cuda_backend_api().release();
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  *why = failure;
  return backend;
}

#define GDMR_REQUIRE_CUDA(var)                                  \
  std::string cuda_skip_reason_;                                \
  CudaBackendApi* var = shared_cuda_backend(&cuda_skip_reason_); \
  if (!var) GTEST_SKIP() << cuda_skip_reason_

// Without a GPU the factory must fail with the documented message, not crash or hang; with one it must work.
TEST(CudaBackend, FactoryReportsTheDevice) {
  try {
    std::unique_ptr<Backend> b = make_cuda_backend();
    EXPECT_EQ(b->name().rfind("cuda (", 0), 0u) << b->name();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("CUDA backend needs an NVIDIA GPU: ", 0), 0u) << e.what();
    GTEST_SKIP() << e.what();
  }
}

// Near-degenerate queries, where the double filter fails and the exact stage decides: the device must give the
// host's sign on every one.
std::vector<PredicateQuery> hard_queries() {
  std::vector<PredicateQuery> q;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // Shewchuk's grid: (0.5 + i ulp, 0.5 + j ulp) against (12, 12), (24, 24): collinear within rounding.
  const double ulp = std::ldexp(1.0, -53);
  for (int i = 0; i < 32; ++i)
    for (int j = 0; j < 32; ++j) q.push_back({{0.5 + i * ulp, 0.5 + j * ulp}, {12, 12}, {24, 24}, {}, false});
  // Random lines with a third point on them, nudged by a few ulps (or not at all), at scales 2^-40 .. 2^40.
  for (int k = 0; k < 2000; ++k) {
    const double s = std::ldexp(1.0, static_cast<int>(k % 81) - 40);
    const Vec2 a{u(rng) * s, u(rng) * s}, b{u(rng) * s, u(rng) * s};
    const double t = u(rng);
    Vec2 c{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
    for (int n = static_cast<int>(k % 5) - 2; n != 0; n += n > 0 ? -1 : 1) c.x = std::nextafter(c.x, n > 0 ? 1e300 : -1e300);
    q.push_back({a, b, c, {}, false});
  }
  // Cocircular integer points (x^2 + y^2 = 5^2 and 65^2), scaled and shifted exactly, plus one-ulp nudges.
  const Vec2 c5[] = {{5, 0}, {4, 3}, {3, 4}, {0, 5}, {-3, 4}, {-4, 3}, {-5, 0}, {-4, -3}, {0, -5}, {3, -4}};
  const Vec2 c65[] = {{65, 0}, {63, 16}, {60, 25}, {56, 33}, {52, 39}, {39, 52}, {33, 56}, {25, 60}, {16, 63}, {0, 65},
                      {-16, 63}, {-63, -16}, {-33, -56}, {25, -60}, {56, -33}};
  for (int scale = -30; scale <= 30; scale += 5) {
    for (double shift : {0.0, 1.0, 1024.0, 3.0e6}) {
      auto map = [&](Vec2 p) { return Vec2{std::ldexp(p.x, scale) + shift, std::ldexp(p.y, scale) - shift}; };
      for (const auto* pts : {static_cast<const Vec2*>(c5), static_cast<const Vec2*>(c65)}) {
        const int n = pts == c5 ? 10 : 15;
        for (int i = 0; i + 3 < n; ++i) {
          Vec2 a = map(pts[i]), b = map(pts[i + 1]), c = map(pts[i + 2]), d = map(pts[(i + 3 + scale + 40) % n]);
          if (orient2d(a, b, c) < 0) std::swap(a, b);
          q.push_back({a, b, c, d, true});
          // One-ulp nudges. A zero coordinate is left alone: its neighbour is a subnormal, outside the exact
          // range of the device's expansion arithmetic (nonzero |x| >= 2^-200, shaders/predicates.glsl), which
          // the GPU backends refuse at load (check_gpu_coordinate_range in refine/gpu_host.h).
          for (int dir : {-1, 1}) {
            Vec2 e = d;
            if (e.x != 0) {
              e.x = std::nextafter(e.x, dir * 1e300);
              q.push_back({a, b, c, e, true});
            }
            e = d;
            if (e.y != 0) {
              e.y = std::nextafter(e.y, dir * 1e300);
              q.push_back({a, b, c, e, true});
            }
          }
        }
      }
    }
  }
  // Random near-cocircular: d on the circumcircle of a random triangle, as rounded.
  for (int k = 0; k < 2000; ++k) {
    const double s = std::ldexp(1.0, static_cast<int>(k % 41) - 20);
    Vec2 a{u(rng) * s, u(rng) * s}, b{u(rng) * s, u(rng) * s}, c{u(rng) * s, u(rng) * s};
    if (orient2d(a, b, c) == 0) continue;
    if (orient2d(a, b, c) < 0) std::swap(a, b);
    const Vec2 o = circumcenter(a, b, c);
    const double r = std::sqrt(dist2(o, a)), th = u(rng) * 3.14159;
    q.push_back({a, b, c, {o.x + r * std::cos(th), o.y + r * std::sin(th)}, true});
  }
  return q;
}

TEST(CudaPredicates, MatchHostOnHardQueries) {
  GDMR_REQUIRE_CUDA(gpu);
  (void)gpu;  // only the device is needed
  const std::vector<PredicateQuery> q = hard_queries();
  const std::vector<int> got = evaluate_predicates_on_device(q);
  ASSERT_EQ(got.size(), q.size());
  size_t zeros = 0, mismatches = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    const PredicateQuery& x = q[i];
    const int want = x.incircle ? incircle(x.a, x.b, x.c, x.d) : orient2d(x.a, x.b, x.c);
    zeros += want == 0;
    if (got[i] != want && ++mismatches <= 10)
      ADD_FAILURE() << "query " << i << (x.incircle ? " incircle" : " orient2d") << ": device " << got[i] << ", host " << want;
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_GT(zeros, 100u) << "the queries should include exact degeneracies";
}

class CudaPasses : public ::testing::TestWithParam<PassCase> {};

TEST_P(CudaPasses, MatchSerialReference) {
  GDMR_REQUIRE_CUDA(gpu);
  expect_passes_match_reference(*gpu, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Assets, CudaPasses, ::testing::ValuesIn(pass_cases()), pass_case_name);

// Whole refinements: converged, accepted by the checker, and with the serial reference's triangle and vertex
// counts (both select by the same total order and reach the same Delaunay meshes, so the same points go in).
struct RefineCase {
  const char* asset;
  double angle, area;
};

class CudaRefine : public ::testing::TestWithParam<RefineCase> {};

TEST_P(CudaRefine, ConvergesLikeTheReference) {
  GDMR_REQUIRE_CUDA(gpu);
  const RefineCase& rc = GetParam();
  Pslg pslg = read_pslg(assets_dir() + "/" + rc.asset);
  std::vector<std::string> warnings;
  validate_pslg(pslg, warnings);
  const InitialTriangulation init = triangulate(pslg, {});
  RefineOptions opt;
  opt.quality = true;
  opt.min_angle_deg = rc.angle;
  opt.max_area = rc.area;
  opt.max_steiner = 2'000'000;  // a runaway must fail, not hang
  opt.max_iterations = 20'000;

  Mesh on_cpu = init.mesh, on_gpu = init.mesh;
  auto cpu = make_cpu_backend();
  const RefineReport rep_cpu = Refiner(*cpu, on_cpu, opt).run();
  const RefineReport rep_gpu = Refiner(*gpu, on_gpu, opt).run();
  EXPECT_EQ(rep_gpu.stop, StopReason::kConverged) << rep_gpu.stop_message;
  EXPECT_EQ(rep_gpu.final.poor, 0u);
  EXPECT_EQ(on_gpu.num_triangles(), on_cpu.num_triangles());
  EXPECT_EQ(on_gpu.num_vertices(), on_cpu.num_vertices());
  EXPECT_EQ(rep_gpu.iterations, rep_cpu.iterations);
  EXPECT_EQ(rep_gpu.final.exempt, rep_cpu.final.exempt);

  CheckOptions chk;
  chk.pslg = &pslg;
  chk.delaunay = true;
  chk.conforming = !(opt.quality && opt.diametral_lenses);  // lenses: constrained Delaunay only
  chk.expected_area = init.domain_area;
  chk.min_angle_deg = opt.min_angle_deg;
  chk.small_angle_deg = opt.shell_angle_deg;
  chk.max_area = opt.max_area;
  const CheckReport r = check_mesh(on_gpu, chk);
  EXPECT_TRUE(r.ok) << r.num_errors << " errors:\n" << r.summary();
}

INSTANTIATE_TEST_SUITE_P(Assets, CudaRefine,
                         ::testing::Values(RefineCase{"key.poly", 30, -1},
                                           RefineCase{"lake_superior_coarse.poly", 30, 5}),
                         [](const ::testing::TestParamInfo<RefineCase>& i) {
                           const std::string n = i.param.asset;
                           return n.substr(0, n.find('.'));
                         });

#endif  // GDMR_HAVE_CUDA

}  // namespace
}  // namespace gdmr
