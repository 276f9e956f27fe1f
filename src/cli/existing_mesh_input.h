// -r (refine an existing mesh): the CLI side of it: which files a run reads (Triangle's names), and the summary
// lines that describe them. The pipeline (api/pipeline.h, MeshSource::from_existing_mesh) reads the mesh instead
// of reading and triangulating a PSLG; everything after (refinement, output, check) is the same.
#pragma once
#include <string>

#include "api/cli_options.h"
#include "api/pipeline.h"

namespace gdmr {

// mesh_base.node and .ele, with -p mesh_base.poly, with -a alone mesh_base.area (Triangle's names).
ExistingMeshFiles existing_mesh_files(const CliOptions& o);

// The "input" summary line: the files read, the counts, the segments recovered. `pslg` is em.pslg, wherever it
// has been moved to.
std::string describe_existing_input(const ExistingMeshFiles& files, const ExistingMesh& em, const Pslg& pslg);

// The "reconstruct" summary line (after Pipeline::triangulate, which takes the mesh over): its triangles and the
// Lawson flips that made them constrained Delaunay.
std::string describe_reconstruction(uint64_t triangles, const ExistingMesh& em);

}  // namespace gdmr
