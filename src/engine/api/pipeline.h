// The meshing pipeline in its stages, the one both front ends run: gdmr::Mesher (api/mesher.h, the library and
// Python) runs every stage in its constructor; the gdmr program (src/cli/run_job.cpp) runs them one by one, so
// that it can print each stage's warnings and summary line before the next stage starts (or fails), as it always
// has. Nothing here prints, and nothing here writes files.
//
//   Pipeline p(opt);             // validates the options, creates the backend (OptionError)
//   p.read(source);              // reads (a file, or -r's existing mesh) and validates the PSLG (InputError)
//   p.triangulate();             // the initial triangulation (or the existing mesh, made constrained Delaunay)
//   p.build_sizing();            // the --size-* field over the initial mesh
//   p.start_refinement();        // the Refiner, when opt.refines() (uploads the mesh to a GPU backend)
//   p.run(progress);             // or step() one iteration at a time; once the bounds hold, the coarsening
//                                //   (coarsen/coarsen.h) runs as the last part of the refinement stage
//
// A Pipeline holds the Refiner, which refers to its backend and mesh: it never moves (Mesher keeps it on the heap).
#pragma once
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mesh_options.h"
#include "../check/checker.h"
#include "../core/mesh.h"
#include "../core/pslg.h"
#include "../refine/driver.h"
#include "../triangulate/existing_mesh.h"
#include "../triangulate/initial_triangulation.h"

namespace gdmr {

// Where the input comes from.
struct MeshSource {
  enum class Kind { kPslg, kFile, kExistingMesh };
  Kind kind = Kind::kPslg;
  Pslg pslg;                   // kPslg: already in memory (api/input.h)
  std::string path;            // kFile: a .poly, or a point set (.node) when `node`
  bool node = false;
  ExistingMeshFiles existing;  // kExistingMesh: -r, a mesh to refine further (triangulate/existing_mesh.h) ...
  std::optional<ExistingMeshParts> existing_parts;  // ... or the same already in memory (api/input.h's arrays)

  static MeshSource from_pslg(Pslg p);
  static MeshSource from_file(std::string path, bool node);
  static MeshSource from_existing_mesh(ExistingMeshFiles files);
  static MeshSource from_existing_mesh(ExistingMeshParts parts);
};

// What the sizing field came out as, for a summary line (the grid itself is the engine's, refine/sizing_field.h).
struct SizingSummary {
  double min_h = 0, max_h = 0;  // the smallest and largest edge length the field asks for
  uint32_t nx = 0, ny = 0;      // grid nodes
};

class Pipeline {
 public:
  using Progress = std::function<bool(const IterationStats&)>;

  // Throws OptionError for options out of range or a backend that cannot be had (its reason as the message).
  explicit Pipeline(const MeshOptions& opt);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // --- the stages, in this order, each once --------------------------------------------------------------------
  // Reads the input (kFile, kExistingMesh), drops its holes under ignore_holes (not for an existing mesh: its holes
  // are carved already) and validates it (not an existing mesh: read_existing_mesh checks it), with warnings.
  void read(MeshSource source);
  // The initial triangulation of the input, or the existing mesh; segments outside the domain are dropped from
  // input() with a warning unless strict_segments.
  void triangulate();
  // The sizing field (MeshOptions::sizing) over the initial mesh's extent; nothing when none is asked for.
  void build_sizing();
  // Creates the Refiner when refinement is asked for (MeshOptions::refines()).
  void start_refinement();

  // --- refinement ----------------------------------------------------------------------------------------------
  bool step();  // one iteration; false once refinement has stopped or when none runs
  bool done() const;
  const RefineReport& run(const Progress& progress = {});
  const RefineReport& report() const;
  bool refining() const { return refiner_.has_value(); }

  // --- results -------------------------------------------------------------------------------------------------
  // The mesh now: mid-run a snapshot fetched from the backend, after run() the refined mesh itself.
  const Mesh& mesh();
  // The initial mesh, kept when the input has vertex attributes and refinement runs (io/vertex_attributes.h
  // interpolates them at Steiner points from it); null otherwise.
  const Mesh* initial_mesh() const { return initial_.num_triangles() ? &initial_ : nullptr; }
  const Pslg& input() const { return input_; }
  const MeshOptions& options() const { return opt_; }
  const RefineOptions& refine_options() const { return ropt_; }
  std::optional<SizingSummary> sizing() const;
  // The backend. `auto` where a GPU may exist is chosen at start_refinement() (or here, if asked first) from the
  // refined size the initial mesh and bounds lead to expect: cpu below kAutoGpuMinTriangles (api/backend_select.h).
  Backend& backend();
  // How `auto` chose, for -V ("auto: cpu, about 5200 triangles expected ..."); empty for a named backend or where
  // no GPU device node exists (auto is then cpu without asking).
  const std::string& auto_note() const { return auto_note_; }
  double domain_area() const { return init_.domain_area; }
  // -r: what was read besides the mesh (counts, flips, attributes); valid after read(); its mesh moves into the
  // pipeline at triangulate().
  const ExistingMesh& existing() const { return existing_; }

  // Warnings of the read stage (input repairs, -r's notes) and of the triangulation stage (dropped segments).
  const std::vector<std::string>& input_warnings() const { return input_warnings_; }
  const std::vector<std::string>& triangulation_warnings() const { return init_.warnings; }

  // Seconds per stage: read (reading and validation), triangulate, refine (Refiner creation to the end of run(),
  // without the coarsening: report().coarsen.seconds).
  double seconds_read() const { return seconds_read_; }
  double seconds_triangulate() const { return seconds_triangulate_; }
  double seconds_refine() const;

  // -r with an .area file: the refined mesh carries the area bounds as region ids; the writers show the .ele's
  // attributes instead, --check tests the bounds (triangulate/existing_mesh.h AreaRegionTables). After run().
  void show_attribute_regions();
  void restore_area_regions();

  // The independent checker's options for the mesh now (the CLI's --check): structure, Delaunay, conformity and
  // area always; the requested bounds only when refinement converged with none broken, and not under -Y/-YY
  // (which may leave encroached subsegments, and with them bad angles).
  CheckOptions check_options() const;
  CheckReport check();

 private:
  using Clock = std::chrono::steady_clock;
  void finish();  // fetches the final mesh once refinement has stopped
  void finished_refinement();  // the final report, after the coarsening where it runs
  void resolve_backend();

  MeshOptions opt_;
  RefineOptions ropt_;
  std::unique_ptr<Backend> backend_;
  bool auto_deferred_ = false;  // `auto` waits for the initial mesh (resolve_backend)
  std::string auto_note_;
  Pslg input_;
  ExistingMesh existing_;
  bool from_existing_ = false;
  std::vector<std::string> input_warnings_;
  InitialTriangulation init_;
  Mesh initial_;
  std::optional<Refiner> refiner_;
  RefineReport no_refinement_;  // the report when refinement was not asked for
  RefineReport report_;         // once finished_: the Refiner's, with the coarsening's part
  bool finished_ = false;       // Refiner::run has fetched the final mesh into init_.mesh
  // Mid-run, the mesh as it stands: init_.mesh is the Refiner's (the CPU backend refines it in place, a GPU
  // backend holds a newer one), so a copy with the backend's arrays fetched into it, as the viewer does.
  Mesh snapshot_;
  bool snapshot_current_ = false;
  double seconds_read_ = 0, seconds_triangulate_ = 0, seconds_refine_ = 0;
  Clock::time_point refine_start_;
};

}  // namespace gdmr
