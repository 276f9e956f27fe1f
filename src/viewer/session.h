// One refinement the viewer shows: the input read, validated and triangulated, a backend, and the Refiner that
// the app steps once per frame. Restart re-runs from the initial triangulation with new settings; open replaces
// everything. The viewer's only host copy of mesh data happens for the cpu backend (its mesh lives in host memory,
// mesh_gpu_view.h uploads it after each step); the Vulkan backend's mesh stays on the device until a save.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/pslg.h"
#include "io/triangle_writer.h"
#include "refine/driver.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {

class VkContext;
class VulkanBackendApi;

enum class BackendChoice { kVulkan, kCpu };
const char* to_string(BackendChoice b);

// Everything that shapes the mesh (what the CLI's switches set, minus output-only ones).
struct SessionSettings {
  RefineOptions refine;
  TriangulateOptions triangulate;  // -D, -c
  BackendChoice backend = BackendChoice::kVulkan;
  bool operator==(const SessionSettings& o) const;
};

struct WorldBounds {
  double x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // empty until a file is open
};

class Session {
 public:
  explicit Session(VkContext& ctx);
  ~Session();

  // Reads (.poly, or .node as a point set), validates, triangulates and starts a refinement. On an error
  // (InputError, ...) the previous session is left as it was and the exception propagates.
  void open(const std::string& path, const SessionSettings& settings);
  // Starts again from the initial triangulation (re-triangulating when -D/-c changed).
  void restart(const SessionSettings& settings);

  bool loaded() const { return refiner_ != nullptr; }
  // One refinement iteration; returns whether refinement goes on. Its wall time is last_step_seconds(). The step
  // that ends refinement with the bounds met also runs the coarsening where the options ask for it
  // (coarsen/coarsen.h, as the CLI does); the mesh shown and saved is then the coarsened one.
  bool step();
  bool done() const { return refiner_ && refiner_->done(); }
  // True when the last step() completed an iteration (so last_winners() index last_candidates()).
  bool last_step_inserted() const { return last_step_inserted_; }
  double last_step_seconds() const { return last_step_seconds_; }

  const Refiner& refiner() const { return *refiner_; }
  const RefineReport& report() const { return refiner_->report(); }
  // What the coarsening did (ran = false until it has run).
  const CoarsenReport& coarsen_report() const { return coarsen_; }
  // The census of the mesh shown once refinement has stopped (the coarsened mesh's where it ran).
  const TriangleCensus& final_census() const { return coarsen_.ran ? coarse_census_ : refiner_->report().final; }
  const SessionSettings& settings() const { return settings_; }
  const std::string& path() const { return path_; }
  const Pslg& pslg() const { return pslg_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  // In the Refiner's frame, as everything drawn is (refine/scaled_frame.h: the identity unless the coordinates are
  // far from 1).
  WorldBounds bounds() const;
  double triangulate_seconds() const { return triangulate_seconds_; }
  std::string backend_name() const;

  uint32_t num_triangles() const;
  uint32_t num_vertices() const;
  uint32_t num_steiner() const;
  uint32_t num_input_vertices() const { return mesh_.num_input_vertices; }

  // The Vulkan backend when it runs this session and holds the mesh shown (its buffers are drawn from), else
  // nullptr (the cpu backend, or a coarsened mesh, which lives on the host).
  const VulkanBackendApi* vulkan() const;
  // The mesh drawn from host memory when vulkan() is null, in the Refiner's frame: the cpu backend's live mesh
  // (refined in place), or the coarsened mesh.
  const Mesh& host_mesh() const { return coarsen_.ran ? coarse_frame_ : mesh_; }

  // Writes the current mesh. The Vulkan backend's mesh is fetched first (the one download a save costs).
  std::vector<std::string> save_triangle(const std::string& base, const TriangleOutputOptions& o);
  void save_vtu(const std::string& path);
  // The CLI's --check on the current mesh (check/checker.h): structure, Delaunay, conformity to the input, area,
  // and the requested bounds once refinement has converged. Returns the verdict or the first problems.
  std::string check(bool& ok);

 private:
  void start();  // new Refiner on a fresh copy of the initial mesh
  void coarsen_final();  // after the last step: the coarsening, where it runs
  const Mesh& current_mesh();

  VkContext& ctx_;
  std::unique_ptr<Backend> cpu_;
  std::unique_ptr<VulkanBackendApi> vk_;  // created on first use: its pipelines take a while to build
  Backend* backend_ = nullptr;
  std::string path_;
  Pslg pslg_;
  InitialTriangulation initial_;
  Mesh mesh_;     // what the Refiner works on (the cpu backend refines it in place)
  Mesh fetched_;  // the Vulkan backend's mesh, downloaded for a save
  std::unique_ptr<Refiner> refiner_;
  CoarsenReport coarsen_;
  TriangleCensus coarse_census_;
  Mesh coarse_;        // the coarsened mesh, in the input's units (saved, checked) ...
  Mesh coarse_frame_;  // ... and in the Refiner's frame (drawn)
  SessionSettings settings_;
  std::vector<std::string> warnings_;
  WorldBounds bounds_;
  double triangulate_seconds_ = 0;
  double last_step_seconds_ = 0;
  bool last_step_inserted_ = false;
};

}  // namespace gdmr
