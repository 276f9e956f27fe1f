// Triangle-compatible output files (.node, .ele, .poly, .edge, .neigh), so meshes feed straight into the tools
// people already use with Shewchuk's Triangle.
//
// Also home of the two small pieces every mesh writer shares: the fast buffered text sink and the rule that
// gives a vertex its boundary marker.
#pragma once
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "../core/mesh.h"
#include "../core/pslg.h"
#include "second_order.h"

namespace gdmr {

struct TriangleOutputOptions {
  bool zero_based = false;         // -z: number from 0 (otherwise the input's own numbering, Pslg::first_index)
  bool write_node = true;          // -N disables
  bool write_ele = true;           // -E disables
  bool write_poly = true;          // -P disables
  bool write_edges = false;        // -e
  bool write_neigh = false;        // -n
  bool region_attributes = false;  // -A: one attribute per triangle, its region's attribute (0 outside regions)
  bool boundary_markers = true;    // -B clears: no marker column in .node, .poly and .edge (headers say 0)
  bool jettison = false;           // -j: leave vertices no triangle uses out of the .node, renumbering the rest
  // Vertex attributes, row-major (io/vertex_attributes.h). Null: computed here without the initial mesh, so
  // free Steiner points get 0; the CLI passes the interpolated ones.
  const std::vector<double>* vertex_attributes = nullptr;
  // -o2: six-node triangles. The .node lists the midpoint nodes after the vertices (marker: their edge's, by
  // Triangle's edge rule; attributes: the mean of the edge's ends), the .ele corners then the midpoints opposite
  // corners 0, 1, 2 (Triangle's order). Null: three-node triangles.
  const SecondOrderNodes* second_order = nullptr;
  // Non-empty: written as "# <comment>" on the line after the header of the .node and .ele (Triangle and
  // io/mesh_reader skip comments). The CLI marks a mesh that does not meet the requested bounds this way.
  std::string comment;
};

// Writes base + ".node", ".ele", ".poly", ".edge", ".neigh" as enabled (base like "out/lake_superior.1").
// Returns the paths written, in that order. Throws InputError when a file cannot be written.
//
// What goes in the files:
//  * every vertex of the mesh is written, used or not (as Triangle without -j; with -j only used ones);
//  * vertex and edge markers follow Triangle's rules (io/boundary_markers.h); -B leaves them out;
//  * attributes: TriangleOutputOptions::vertex_attributes (io/vertex_attributes.h: Triangle's interpolation);
//  * .poly lists every subsegment once with its marker, then the input holes, then the regions;
//  * .neigh uses Triangle's convention: neighbour j lies opposite vertex j, -1 where there is none.
std::vector<std::string> write_triangle_files(const std::string& base, const Mesh& m, const Pslg& input,
                                              const TriangleOutputOptions& o);

// Buffered writer for large text files: numbers go through std::to_chars into one big buffer that is flushed
// with fwrite, which is what makes millions of lines cheap. Doubles are written in the shortest form that reads
// back to the same bits (so coordinates round-trip exactly).
class TextFile {
 public:
  explicit TextFile(const std::string& path);  // throws InputError when the file cannot be opened
  ~TextFile();
  TextFile(const TextFile&) = delete;
  TextFile& operator=(const TextFile&) = delete;

  TextFile& put(char c) {
    reserve(1);
    buf_[len_++] = c;
    return *this;
  }
  TextFile& put(const std::string& s) { return put(s.data(), s.size()); }
  TextFile& put(const char* s, size_t n);
  template <class Int>
  TextFile& num(Int v) {
    reserve(24);
    len_ = static_cast<size_t>(std::to_chars(buf_.data() + len_, buf_.data() + buf_.size(), v).ptr - buf_.data());
    return *this;
  }
  TextFile& num(double v);
  // Flushes and closes; throws InputError on a write error (a full disk shows up here, not in the destructor).
  void close();

 private:
  void reserve(size_t n) {
    if (len_ + n > buf_.size()) flush();
  }
  void flush();
  std::string path_;
  std::FILE* f_ = nullptr;
  std::vector<char> buf_;
  size_t len_ = 0;
  bool failed_ = false;
};

}  // namespace gdmr
