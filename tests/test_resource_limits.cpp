// What happens when a backend runs into a resource limit or a device failure (issue 7):
//  * a LimitError from any pass stops refinement like a cap (StopReason::kResourceLimit) and the mesh handed back
//    is that of the last completed iteration: valid, Delaunay, conforming to the input, and its census and counts
//    agree with it. A limit inside the flips leaves a mesh that is not yet Delaunay on the backend; the driver
//    finishes the flips on the host. Exercised through a backend wrapper that throws at a chosen pass (the serial
//    reference does the work), and for real through the Vulkan --gpu-memory budget;
//  * Vulkan failures (device loss, through VkContext's fault injection) and CUDA errors name the pass they happened
//    in.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "backend_params.h"
#include "check/checker.h"
#include "core/error.h"
#include "core/mesh_ops.h"
#include "io/poly_reader.h"
#include "refine/driver.h"
#include "triangulate/initial_triangulation.h"
#ifdef GDMR_HAVE_VULKAN
#include "backends/vulkan/vk_check.h"
#include "vk_test_support.h"
#endif
#ifdef GDMR_HAVE_CUDA
#include "backends/cuda/cuda_check.h"
#endif

namespace gdmr {
namespace {

const std::string kKey = std::string(GDMR_ASSETS_DIR) + "/key.poly";

// The serial reference, except that the `nth` call (0-based) of pass `pass` throws LimitError before doing
// anything. At "flip" it also records whether the mesh then needed flips, so a test can tell that the driver's
// host-side flips were what made it Delaunay.
class LimitAt final : public Backend {
 public:
  LimitAt(std::string pass, int nth) : pass_(std::move(pass)), nth_(nth), inner_(make_cpu_backend()) {}
  std::string name() const override { return "limit-at-" + pass_; }
  void load(Mesh& mesh, const RefineOptions& opt) override {
    mesh_ = &mesh;
    hit("load");
    inner_->load(mesh, opt);
  }
  void classify_segments(CandidateSet& out) override {
    hit("classify_segments");
    inner_->classify_segments(out);
  }
  TriangleCensus classify_triangles(CandidateSet& out) override {
    hit("classify_triangles");
    return inner_->classify_triangles(out);
  }
  void insert(const CandidateSet& set, std::span<const uint32_t> winners) override {
    hit("insert");
    inner_->insert(set, winners);
  }
  uint64_t flip() override {
    if (pass_ == "flip" && calls_ == nth_) needed_flips_ = any_edge_needs_flip(*mesh_);
    hit("flip");
    return inner_->flip();
  }
  TriangleCensus census() override { return inner_->census(); }
  void fetch(Mesh& out) override { inner_->fetch(out); }
  uint32_t num_triangles() const override { return inner_->num_triangles(); }
  uint32_t num_vertices() const override { return inner_->num_vertices(); }
  bool needed_flips() const { return needed_flips_; }

  static bool any_edge_needs_flip(const Mesh& m) {
    for (uint32_t t = 0; t < m.num_triangles(); ++t)
      for (uint32_t i = 0; i < 3; ++i)
        if (edge_needs_flip(m, GDMR_EDGE_REF(t, i))) return true;
    return false;
  }

 private:
  void hit(const char* pass) {
    if (pass_ != pass) return;
    if (calls_++ == nth_) throw LimitError("test limit in " + pass_);
  }
  std::string pass_;
  int nth_, calls_ = 0;
  std::unique_ptr<Backend> inner_;
  Mesh* mesh_ = nullptr;
  bool needed_flips_ = false;
};

RefineOptions key_options() {
  RefineOptions o;
  o.quality = true;
  o.min_angle_deg = 30;
  o.max_area = 0.01;
  return o;
}

// Everything but the bounds: a stopped run's mesh must still be a correct mesh of the input.
void expect_sound(const Mesh& m, const Pslg& p, const InitialTriangulation& init) {
  CheckOptions c;
  c.pslg = &p;
  c.expected_area = init.domain_area;
  const CheckReport r = check_mesh(m, c);
  EXPECT_TRUE(r.ok) << r.summary();
}

TEST(ResourceLimit, StopsLikeACapWithTheLastCompletedMesh) {
  const Pslg p = read_pslg(kKey);
  struct Case {
    const char* pass;
    int nth;
  };
  for (const Case c : {Case{"load", 0}, Case{"classify_segments", 0}, Case{"classify_segments", 5},
                       Case{"classify_triangles", 3}, Case{"insert", 4}, Case{"flip", 0}, Case{"flip", 6}}) {
    SCOPED_TRACE(std::string(c.pass) + " #" + std::to_string(c.nth));
    InitialTriangulation init = triangulate(p, {});
    const uint32_t initial_vertices = init.mesh.num_vertices();
    LimitAt backend(c.pass, c.nth);
    Refiner refiner(backend, init.mesh, key_options());
    const RefineReport& r = refiner.run();
    EXPECT_EQ(r.stop, StopReason::kResourceLimit);
    EXPECT_EQ(r.stop_message, std::string("test limit in ") + c.pass);
    EXPECT_FALSE(meets_bounds(r));
    const Mesh& m = init.mesh;
    expect_sound(m, p, init);
    EXPECT_EQ(r.steiner_points, m.num_vertices() - initial_vertices);
    // The final census is the delivered mesh's own.
    Mesh copy = m;
    std::unique_ptr<Backend> cpu = make_cpu_backend();
    cpu->load(copy, key_options());
    const TriangleCensus fresh = cpu->census();
    EXPECT_EQ(r.final.triangles, fresh.triangles);
    EXPECT_EQ(r.final.poor, fresh.poor);
    EXPECT_EQ(r.final.exempt, fresh.exempt);
    if (std::string(c.pass) == "load") {
      EXPECT_EQ(r.iterations, 0u);
    }
    if (std::string(c.pass) == "flip") {
      EXPECT_TRUE(backend.needed_flips());  // the host's flips made it Delaunay, not the backend's
      EXPECT_EQ(r.iterations, static_cast<uint32_t>(c.nth + 1));  // the interrupted iteration counts: its points are in
    }
  }
}

// A limit inside the flips of a run in a scaled frame: the mesh still comes back in the input's units.
TEST(ResourceLimit, InAScaledFrameTheMeshComesBackUnscaled) {
  Pslg p = read_pslg(kKey);
  for (Vec2& v : p.points) v = {std::ldexp(v.x, -600), std::ldexp(v.y, -600)};
  for (Hole& h : p.holes) h.p = {std::ldexp(h.p.x, -600), std::ldexp(h.p.y, -600)};
  InitialTriangulation init = triangulate(p, {});
  LimitAt backend("flip", 3);
  RefineOptions o = key_options();
  o.max_area = std::ldexp(o.max_area, -1200);
  Refiner refiner(backend, init.mesh, o);
  EXPECT_EQ(refiner.frame().exponent(), 598);  // |x| <= 5.35 * 2^-600 goes to [1, 2)
  const RefineReport& r = refiner.run();
  EXPECT_EQ(r.stop, StopReason::kResourceLimit);
  for (uint32_t v = 0; v < p.points.size(); ++v) ASSERT_TRUE(init.mesh.points[v].x == p.points[v].x && init.mesh.points[v].y == p.points[v].y);
  expect_sound(init.mesh, p, init);
}

// Refiner::snapshot gives the mesh as it stands in the input's units, whatever the frame and the backend, and a
// Refiner destroyed without run() leaves the caller's mesh in the input's units too.
TEST(ScaledFrameRefiner, SnapshotAndDestructorHandBackInputUnits) {
  Pslg p = read_pslg(kKey);
  for (Vec2& v : p.points) v = {std::ldexp(v.x, 900), std::ldexp(v.y, 900)};
  for (Hole& h : p.holes) h.p = {std::ldexp(h.p.x, 900), std::ldexp(h.p.y, 900)};
  InitialTriangulation init = triangulate(p, {});
  Mesh working = init.mesh;
  {
    std::unique_ptr<Backend> cpu = make_cpu_backend();
    Refiner refiner(*cpu, working, key_options());
    for (int i = 0; i < 3; ++i) refiner.step();
    Mesh snap;
    refiner.snapshot(snap);
    EXPECT_GT(snap.num_vertices(), init.mesh.num_vertices());
    for (uint32_t v = 0; v < p.points.size(); ++v) ASSERT_TRUE(snap.points[v].x == p.points[v].x);
    expect_sound(snap, p, init);
    EXPECT_THROW(refiner.snapshot(working), std::invalid_argument);
  }
  // The cpu backend refined `working` in place; the destructor took it back out of the frame.
  for (uint32_t v = 0; v < p.points.size(); ++v) ASSERT_TRUE(working.points[v].x == p.points[v].x);
  expect_sound(working, p, init);
}

#ifdef GDMR_HAVE_VULKAN
TEST(VulkanErrors, DeviceLossMessageSaysWhatHappened) {
  try {
    throw_vk_error(VK_ERROR_DEVICE_LOST, "vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX)", "vk_context.cpp", 430);
    FAIL() << "no exception";
  } catch (const DeviceLostError& e) {
    const std::string w = e.what();
    EXPECT_EQ(e.result(), VK_ERROR_DEVICE_LOST);
    EXPECT_NE(w.find("Vulkan device lost (a shader faulted, ran past the driver's watchdog, or the driver reset the GPU)"),
              std::string::npos) << w;
    EXPECT_NE(w.find("vk_context.cpp:430: vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX) failed: "
                     "VK_ERROR_DEVICE_LOST (-4)"),
              std::string::npos) << w;
  }
  try {
    throw_vk_error(VK_ERROR_OUT_OF_DEVICE_MEMORY, "vkQueueSubmit(q, 1, &si, fence)", "x.cpp", 1);
  } catch (const DeviceLostError&) {
    FAIL() << "only VK_ERROR_DEVICE_LOST is a device loss";
  } catch (const VulkanError& e) {
    EXPECT_NE(std::string(e.what()).find("VK_ERROR_OUT_OF_DEVICE_MEMORY (-2)"), std::string::npos) << e.what();
  }
}

// One budgeted backend on the shared bare context serves the fault-injection and the budget tests (creating the
// pipelines is the slow part on lavapipe).
VulkanBackendApi* budgeted_vulkan_backend(std::string& why) {
  static std::unique_ptr<VulkanBackendApi> backend;
  static std::string failure;
  if (!backend && failure.empty()) {
    VkContext* ctx = shared_context(failure);
    if (ctx) {
      VulkanBackendOptions o;
      o.context = ctx;
      o.memory_budget = uint64_t(3) << 19;  // 1.5 MiB: key.poly fits at -a0.01, not at -a0.0002
      backend = make_vulkan_backend(o);
    }
  }
  why = failure;
  return backend.get();
}

// A device loss in the middle of refinement (injected: the submit completes, then its fence wait reports
// VK_ERROR_DEVICE_LOST) ends the run with a DeviceLostError naming the pass that was running.
TEST(VulkanErrors, DeviceLossNamesThePass) {
  std::string why;
  VulkanBackendApi* vk = budgeted_vulkan_backend(why);
  if (!vk) GTEST_SKIP() << "no usable Vulkan device: " << why;
  VkContext& ctx = const_cast<VkContext&>(vk->context());  // the test's own context (shared_context)
  const Pslg p = read_pslg(kKey);
  std::vector<std::string> seen;
  for (const uint32_t after : {0u, 2u, 5u, 9u, 14u, 20u, 27u}) {
    InitialTriangulation init = triangulate(p, {});
    ctx.inject_wait_failure(VK_ERROR_DEVICE_LOST, after);
    try {
      Refiner refiner(*vk, init.mesh, key_options());
      refiner.run();
      ADD_FAILURE() << "the injected device loss after " << after << " submits was not reported";
    } catch (const DeviceLostError& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find("Vulkan device lost"), std::string::npos) << w;
      EXPECT_NE(w.find("VK_ERROR_DEVICE_LOST"), std::string::npos) << w;
      const bool named = w.find("[during pass ") != std::string::npos || w.find("[during step ") != std::string::npos;
      EXPECT_TRUE(named) << w;
      seen.push_back(w.substr(w.find("[during")));
    }
    ctx.inject_wait_failure(VK_SUCCESS);  // disarm, should it not have fired
  }
  for (const std::string& s : seen) std::printf("[ dev lost  ] %s\n", s.c_str());
  // The losses land in different places: both a pass's own submit and a later transfer are named.
  bool pass = false, step = false;
  for (const std::string& s : seen) (s.rfind("[during pass ", 0) == 0 ? pass : step) = true;
  EXPECT_TRUE(pass);
  EXPECT_TRUE(step);
}

// The real --gpu-memory budget: the run stops as a resource limit, with a sound mesh of the last iteration.
TEST(VulkanErrors, MemoryBudgetStopsWithASoundMesh) {
  std::string why;
  VulkanBackendApi* vk = budgeted_vulkan_backend(why);
  if (!vk) GTEST_SKIP() << "no usable Vulkan device: " << why;
  const Pslg p = read_pslg(kKey);
  InitialTriangulation init = triangulate(p, {});
  RefineOptions o = key_options();
  o.max_area = 0.0002;
  Refiner refiner(*vk, init.mesh, o);
  const RefineReport& r = refiner.run();
  EXPECT_EQ(r.stop, StopReason::kResourceLimit) << r.stop_message;
  EXPECT_NE(r.stop_message.find("GPU memory budget of 1.5 MiB exceeded: growing "), std::string::npos) << r.stop_message;
  EXPECT_GT(r.iterations, 0u);
  expect_sound(init.mesh, p, init);
  EXPECT_EQ(r.steiner_points, init.mesh.num_steiner());
}
#endif

#ifdef GDMR_HAVE_CUDA
// CUDA errors (no GPU needed to format them): the pass and its kernels come first, then the failing call and the
// runtime's own words.
TEST(CudaErrors, NameThePassAndItsKernels) {
  const CudaError raw("cudaMemcpy(dst, src, 64, cudaMemcpyDeviceToHost)", cudaErrorIllegalAddress);
  EXPECT_EQ(raw.code(), cudaErrorIllegalAddress);
  const CudaError placed = raw.during("insert", "insert, insert_link");
  const std::string w = placed.what();
  EXPECT_EQ(w.rfind("CUDA error in pass insert (kernels launched: insert, insert_link): cudaMemcpy(dst, src, 64, "
                    "cudaMemcpyDeviceToHost): ",
                    0),
            0u)
      << w;
  EXPECT_NE(w.find("(cudaErrorIllegalAddress)"), std::string::npos) << w;
  EXPECT_EQ(placed.code(), cudaErrorIllegalAddress);
  EXPECT_EQ(std::string(placed.during("flip", "flip_mark").what()), w);  // placed once, where it surfaced
  EXPECT_EQ(std::string(raw.during("load", "").what()).rfind("CUDA error in pass load: cudaMemcpy", 0), 0u);
}
#endif

}  // namespace
}  // namespace gdmr
