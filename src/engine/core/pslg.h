// The input: a planar straight-line graph as Triangle's .poly describes it, plus where each item came from so
// that every later error can name the file and line.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace gdmr {

struct Vec2 {
  double x = 0, y = 0;
};

struct SourceLine {
  std::string file;  // path as given by the user
  int line = 0;      // 1-based line number in that file, 0 when made in memory
};

struct Segment {
  uint32_t a = 0, b = 0;  // 0-based vertex ids
  int marker = 0;         // Triangle boundary marker
};

struct Hole {
  Vec2 p;
};

// A regional attribute and/or area constraint, seeded at p and spreading up to segments (Triangle's -A / -a).
struct Region {
  Vec2 p;
  double attribute = 0;
  double max_area = -1;  // <= 0: no constraint
};

struct Pslg {
  std::vector<Vec2> points;
  std::vector<int> point_markers;               // one per point
  std::vector<std::vector<double>> point_attrs;  // per point, may be empty
  int num_point_attrs = 0;
  std::vector<Segment> segments;
  std::vector<Hole> holes;
  std::vector<Region> regions;
  bool has_segments_section = false;  // a .node alone has none: triangulate the convex hull of the points

  // Provenance for error messages (same indexing as the arrays above; may be empty for in-memory input).
  std::vector<SourceLine> point_lines, segment_lines, hole_lines, region_lines;
  // After validation (io/pslg_validate.h): each segment's 0-based index in the input as given (the pieces of a
  // split segment keep it), so later messages name it as the user numbered it. Empty: the index itself.
  std::vector<uint32_t> segment_origin;
  std::string source;  // file the PSLG was read from ("" when built in memory)
  int first_index = 1; // 0 or 1: the numbering the file used (output uses the same unless -z)
};

}  // namespace gdmr
