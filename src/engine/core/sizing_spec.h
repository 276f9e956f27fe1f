// What a user sizing field is made from (the --size-* switches, a library caller's request): sources and the
// gradation bound. Plain input data, like core/pslg.h, so that readers (io/sizing_reader.h) can fill it without
// knowing how refine/sizing_field.h turns it into the grid every backend evaluates.
#pragma once
#include <vector>

#include "mesh.h"

namespace gdmr {

struct SizeSource {
  Vec2 p;
  double h = 0;  // target edge length at p (> 0)
};

struct SizingSpec {
  std::vector<SizeSource> points;  // point sources
  double boundary_size = -1;       // > 0: this size along every input segment
  // A background mesh (any triangulation) with a size per vertex, interpolated linearly on its triangles.
  const Mesh* background = nullptr;
  std::vector<double> background_h;
  double max_size = -1;            // > 0: a cap everywhere (a uniform field on its own)
  double gradation = 0.3;          // g > 0: sizes grow by at most g per unit length
  int resolution = 512;            // grid nodes along the longer side of the domain's bounding box

  bool active() const { return !points.empty() || boundary_size > 0 || background || max_size > 0; }
};

}  // namespace gdmr
