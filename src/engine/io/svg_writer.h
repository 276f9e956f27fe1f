// Pictures of a mesh: triangles filled by their smallest angle, thin edges, input segments thick black, a legend
// for the colour ramp. Two renderings of the same picture:
//   write_svg  vector output, for papers and zooming into small meshes;
//   write_png  a built-in software rasteriser writing an 8-bit palette PNG (zlib-compressed, CRC32 done here),
//              so millions of triangles still give a small, fast file.
// The y axis points up (the picture is flipped relative to SVG/PNG pixel rows).
#pragma once
#include <cstdint>
#include <string>

#include "../core/mesh.h"

namespace gdmr {

struct SvgOptions {
  int width_px = 1600;     // picture width; the height follows the domain's aspect ratio (capped at 2x the width)
  bool draw_edges = true;  // thin triangle edges (switched off automatically where they would drown the fill)
  bool legend = true;      // colour bar with degree labels below the mesh
};

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

// The colour ramp both writers use: dark red at 0 degrees, through orange and yellow (30) and green (50) to blue
// at 60 degrees and beyond (60 is the largest smallest angle a triangle can have). NaN (a triangle with a
// zero-length edge) maps to the 0-degree colour.
Rgb min_angle_colour(double deg);

// SVG file size: about 75 bytes per triangle (edge strokes cost nothing extra: they are set once on the group)
// plus ~30 per subsegment. All triangles are always written, so the picture stays exact and a mesh of 2M
// triangles gives roughly 150 MB; use write_png for big meshes. Edge strokes are left out when there are more
// than 200k triangles or the mean triangle covers fewer than 6 square pixels. The file starts directly with
// <svg (no XML declaration).
// Throws InputError when the file cannot be written.
void write_svg(const std::string& path, const Mesh& m, const SvgOptions& o);

// PNG: width_px x height, 8-bit palette, uncompressed (about width x height bytes whatever the mesh size).
// Each pixel centre takes the colour of a triangle containing it (vertices are snapped to 1/256 pixel and the
// inside test is exact, so a mesh that tiles its domain leaves no gaps); the ramp is quantised to 0.5 degrees.
// Edges are drawn only in triangles whose inradius is at least 2 pixels; segments are 2+ pixels wide, black.
// Legend labels are 0..60 in a built-in bitmap font. Throws InputError when the file cannot be written.
void write_png(const std::string& path, const Mesh& m, const SvgOptions& o);

}  // namespace gdmr
