// The library's meshing pipeline, without files or printing: api/pipeline.h's stages, the ones the CLI runs
// (src/cli/run_job.cpp), all run by the constructor:
//   backend (api/backend_select) -> validate_pslg -> triangulate -> Refiner (refine/driver) -> arrays, stats, check.
//
//   gdmr::Mesher m(gdmr::read_input("key.poly"), opt);   // validates, triangulates; throws InputError/OptionError
//   while (m.step()) show(m.report().per_iteration.back()); // one refinement iteration at a time ...
//   m.run([](const gdmr::IterationStats& it) { return true; });  // ... or to the end, with a progress callback
//   gdmr::MeshArrays a = m.arrays();                         // vertices, triangles, neighbours, subsegments, ...
//
// Errors: InputError ("file:line: problem", or "<input>: ..." for arrays) for a bad input, with the CLI's message;
// OptionError for a bad option or an unavailable backend. A resource limit met while refining (the GPU memory
// budget, device memory) is not an exception: the run stops with report().stop == StopReason::kResourceLimit and
// the mesh of the last completed iteration, as the CLI's --partial writes it.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mesh_arrays.h"
#include "mesh_options.h"
#include "pipeline.h"
#include "../check/checker.h"
#include "../check/quality_stats.h"
#include "../core/mesh.h"
#include "../core/pslg.h"
#include "../refine/driver.h"

namespace gdmr {

struct MeshStats {
  std::string backend;           // the backend that ran, with its device ("cpu", "vulkan (NVIDIA H100 ...)")
  bool refined = false;          // refinement ran (MeshOptions::refines())
  // Refinement converged and no triangle breaks the bounds: not stopped early (Steiner or iteration cap, mean
  // quality, abort), and -Y/-YY forbade no split the bounds needed. True when no refinement was asked for.
  bool bounds_met = true;
  RefineReport refine;           // stop reason, iterations, Steiner points, census, phase and per-iteration times
  QualityStats quality;          // of the current mesh: angles, areas, quality, histograms
  uint64_t triangles = 0, vertices = 0, steiner_points = 0, subsegments = 0;
  double domain_area = 0;        // the area the initial triangulation covers (the refined mesh covers the same)
  double seconds_validate = 0, seconds_triangulate = 0, seconds_refine = 0;
  std::vector<std::string> warnings;  // input repairs, ignored regions, option notes: what the CLI prints as warnings
};

class Mesher {
 public:
  // Called after every iteration of run(); return false to stop (the report then says "aborted").
  using Progress = std::function<bool(const IterationStats&)>;

  // Creates the backend, validates the input (repairing what validate_pslg repairs, with warnings) and builds the
  // initial triangulation. Nothing is refined yet.
  Mesher(Pslg input, const MeshOptions& opt);
  // The same from any source (api/pipeline.h): a file, or an existing mesh to refine further (Triangle's -r, from
  // files or from arrays: existing_mesh_from_arrays in api/input.h).
  Mesher(MeshSource source, const MeshOptions& opt);
  ~Mesher();
  Mesher(Mesher&&) noexcept;
  Mesher& operator=(Mesher&&) noexcept;

  // One refinement iteration. Returns false once refinement has stopped (report().stop says why) or when none was
  // asked for. The iteration's numbers are report().per_iteration.back().
  bool step();
  bool done() const;
  // Runs the remaining iterations; `progress` sees each one.
  const RefineReport& run(const Progress& progress = {});
  const RefineReport& report() const;

  // The mesh now (brought from the GPU first when a GPU backend holds a newer one).
  const Mesh& mesh();
  MeshArrays arrays();
  MeshStats stats();
  // The independent checker (check/checker.h) with the CLI's --check options (Pipeline::check_options): the
  // requested bounds are checked only when stats().bounds_met (and not under -Y/-YY); structure, Delaunay,
  // conformity and area always.
  CheckReport check();

  const Pslg& input() const;  // as validated: duplicates removed, crossing segments split at shared vertices
  const MeshOptions& options() const;
  Backend& backend();

 private:
  std::unique_ptr<Pipeline> p_;  // on the heap: its Refiner refers to its backend and mesh
  std::vector<std::string> option_warnings_;
};

// The whole pipeline in one call.
struct MeshResult {
  MeshArrays mesh;
  MeshStats stats;
};
MeshResult refine(Pslg input, const MeshOptions& opt, const Mesher::Progress& progress = {});

}  // namespace gdmr
