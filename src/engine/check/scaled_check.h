// The checker and the quality statistics for meshes far from 1 in magnitude (see refine/scaled_frame.h): below
// 1e-150 or so squared lengths underflow, above 1e150 they overflow, and angles and areas measured in the input's
// units come out as 0, NaN or inf. When the mesh needs a frame these measure an exactly scaled copy instead and
// give lengths and areas back in the input's units (an area that is not representable there, such as the 1e-600
// of a 1e-300 domain, comes back as 0 or inf). Error messages then quote the copy's coordinates and say so.
#pragma once
#include <optional>

#include "checker.h"
#include "quality_stats.h"

namespace gdmr {

// std::nullopt when the mesh needs no frame (the caller then measures it as it is).
std::optional<CheckReport> check_mesh_in_frame(const Mesh& m, const CheckOptions& opt);
std::optional<QualityStats> quality_stats_in_frame(const Mesh& m, unsigned threads, size_t parallel_min_triangles);

}  // namespace gdmr
