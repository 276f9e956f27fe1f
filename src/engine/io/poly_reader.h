// Readers for Triangle's input formats (.node, .poly). They only parse: every syntactic problem is an InputError
// naming file:line, and geometric checks (duplicates, crossings) are left to validate_pslg (pslg_validate.h).
//
// Where Triangle is lenient and a mistake would silently change the geometry, these readers are strict (see
// docs/INPUT_ERRORS.md for every message):
//  * every field the header declares must be present on each line, and no more (Triangle fills missing
//    attributes/markers with 0 and ignores extra fields; here a wrong column count means a wrong header);
//  * vertices must be numbered consecutively from the first one's number, which must be 0 or 1 (Triangle
//    ignores later numbers, but segments refer to vertices by number, so a gap would connect the wrong ones);
//  * a region line may omit its maximum area (then it carries no constraint); the attribute is required;
//  * non-blank lines after the last section are an error (usually a count that is too small).
// Header fields Triangle lets you omit keep its defaults: dimension 2, 0 attributes, 0 markers.
// Segment, hole and region numbers must be integers but are otherwise ignored, as in Triangle.
#pragma once
#include <string>

#include "../core/pslg.h"

namespace gdmr {

// Reads a .poly file, or a .node file when the path ends in ".node" (then has_segments_section is false).
// A .poly whose vertex count is 0 takes its vertices from the .node file beside it (same base name), as Triangle
// does. Indices in the result are 0-based; first_index records the file's numbering (0 or 1). point_lines and
// the other *_lines name the file and line of every item; point_attrs holds one vector per point when the file
// declares attributes and is empty otherwise. Throws InputError("file:line: what is wrong").
Pslg read_pslg(const std::string& path);

// Reads a .node file alone: a point set, triangulated over its convex hull.
Pslg read_node(const std::string& path);

// The .node file a .poly with no vertices of its own reads: "dir/a.poly" -> "dir/a.node".
std::string node_path_beside(const std::string& poly_path);

}  // namespace gdmr
