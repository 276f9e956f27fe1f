// -r (refine an existing mesh): the CLI side of triangulate/existing_mesh.h: which files a run reads, and the
// summary lines that describe them. run_job starts from the ExistingMesh instead of reading and triangulating a
// PSLG; everything after (refinement, output, check) is the same pipeline.
#pragma once
#include <string>

#include "api/cli_options.h"
#include "triangulate/existing_mesh.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {

// mesh_base.node and .ele, with -p mesh_base.poly, with -a alone mesh_base.area (Triangle's names).
ExistingMeshFiles existing_mesh_files(const CliOptions& o);

// The "input" summary line: the files read, the counts, the segments recovered. `pslg` is em.pslg, wherever it
// has been moved to.
std::string describe_existing_input(const ExistingMeshFiles& files, const ExistingMesh& em, const Pslg& pslg);

// The "reconstruct" summary line (after take_initial_mesh): the triangles and the Lawson flips that made them
// constrained Delaunay.
std::string describe_reconstruction(const InitialTriangulation& init, const ExistingMesh& em);

// Moves the mesh and its area into the InitialTriangulation the pipeline refines; the rest stays in `em`.
InitialTriangulation take_initial_mesh(ExistingMesh& em);

}  // namespace gdmr
