#include "io/triangle_writer.h"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "core/error.h"
#include "core/geometry.h"
#include "io/boundary_markers.h"
#include "io/vertex_attributes.h"

namespace gdmr {

// ---- TextFile ----------------------------------------------------------------------------------------------

TextFile::TextFile(const std::string& path) : path_(path), buf_(size_t(4) << 20) {
  f_ = std::fopen(path.c_str(), "wb");
  if (!f_) throw InputError(path + ": cannot open for writing: " + std::strerror(errno));
}

TextFile::~TextFile() {
  if (f_) {
    flush();
    std::fclose(f_);
  }
}

TextFile& TextFile::put(const char* s, size_t n) {
  if (len_ + n > buf_.size()) {
    flush();
    if (n > buf_.size()) {  // a huge string: straight through
      if (std::fwrite(s, 1, n, f_) != n) failed_ = true;
      return *this;
    }
  }
  std::memcpy(buf_.data() + len_, s, n);
  len_ += n;
  return *this;
}

TextFile& TextFile::num(double v) {
  reserve(32);  // the shortest round-trip form of a double never exceeds 24 characters
  len_ = static_cast<size_t>(std::to_chars(buf_.data() + len_, buf_.data() + buf_.size(), v).ptr - buf_.data());
  return *this;
}

void TextFile::flush() {
  if (len_ && std::fwrite(buf_.data(), 1, len_, f_) != len_) failed_ = true;
  len_ = 0;
}

void TextFile::close() {
  if (!f_) return;
  flush();
  const bool bad = std::fclose(f_) != 0 || failed_;
  f_ = nullptr;
  if (bad) throw InputError(path_ + ": write failed: " + std::strerror(errno));
}

// ---- the files -------------------------------------------------------------------------------------------------

namespace {

// Each edge once: the side with the smaller reference speaks for a shared edge. A subsegment whose twin does
// not carry the segment (it should) is still written once, from the side that has it.
bool first_side(const Mesh& m, uint32_t ref) {
  const uint32_t tw = m.twin(ref);
  return tw == GDMR_NONE || ref < tw;
}

bool is_subsegment_once(const Mesh& m, uint32_t ref) {
  if (m.seg(ref) == GDMR_NONE) return false;
  const uint32_t tw = m.twin(ref);
  return tw == GDMR_NONE || ref < tw || m.seg(tw) == GDMR_NONE;
}

// Output number of every vertex: v + first, or with -j the rank among the used vertices (-1: not written).
std::vector<int64_t> vertex_numbers(const Mesh& m, int first, bool jettison) {
  std::vector<int64_t> id(m.num_vertices());
  if (!jettison) {
    for (uint32_t v = 0; v < m.num_vertices(); ++v) id[v] = int64_t(v) + first;
    return id;
  }
  std::vector<char> used(m.num_vertices(), 0);
  for (uint32_t x : m.tri_v) used[x] = 1;
  int64_t next = first;
  for (uint32_t v = 0; v < m.num_vertices(); ++v) id[v] = used[v] ? next++ : -1;
  return id;
}

struct Numbering {
  std::vector<int64_t> vertex;  // output number per vertex
  int64_t first_midpoint = 0;   // -o2: output number of midpoint node 0
  const SecondOrderNodes* so = nullptr;
  int first = 1;                // first triangle / edge / segment number
  bool markers = true;          // -B clears
};

void put_comment(TextFile& f, const std::string& comment) {
  if (!comment.empty()) f.put("# ").put(comment).put('\n');
}

void write_node(const std::string& path, const Mesh& m, const Pslg& in, const Numbering& nb,
                const std::vector<double>& attrs, const std::string& comment) {
  TextFile f(path);
  const int na = in.num_point_attrs;
  uint64_t written = 0;
  for (int64_t id : nb.vertex) written += id >= 0;
  if (nb.so) written += nb.so->points.size();
  const std::vector<int> marker = nb.markers ? vertex_markers(m, &in) : std::vector<int>();
  f.num(written).put(" 2 ").num(na).put(nb.markers ? " 1\n" : " 0\n");
  put_comment(f, comment);
  for (uint32_t v = 0; v < m.num_vertices(); ++v) {
    if (nb.vertex[v] < 0) continue;
    f.num(nb.vertex[v]).put(' ').num(m.points[v].x).put(' ').num(m.points[v].y);
    for (int j = 0; j < na; ++j) f.put(' ').num(attrs[size_t(v) * na + j]);
    if (nb.markers) f.put(' ').num(marker[v]);
    f.put('\n');
  }
  if (nb.so) {
    const std::vector<double> mid = midpoint_attributes(m, *nb.so, attrs, na);
    for (size_t i = 0; i < nb.so->points.size(); ++i) {
      f.num(nb.first_midpoint + int64_t(i)).put(' ').num(nb.so->points[i].x).put(' ').num(nb.so->points[i].y);
      for (int j = 0; j < na; ++j) f.put(' ').num(mid[i * na + j]);
      if (nb.markers) f.put(' ').num(edge_marker(m, nb.so->edge[i]));
      f.put('\n');
    }
  }
  f.close();
}

void write_ele(const std::string& path, const Mesh& m, const Numbering& nb, bool attrs, const std::string& comment) {
  TextFile f(path);
  f.num(m.num_triangles()).put(nb.so ? " 6 " : " 3 ").num(attrs ? 1 : 0).put('\n');
  put_comment(f, comment);
  for (uint32_t t = 0; t < m.num_triangles(); ++t) {
    f.num(int64_t(t) + nb.first);
    for (int i = 0; i < 3; ++i) f.put(' ').num(nb.vertex[m.tri_v[3 * t + i]]);
    if (nb.so)
      for (int j = 0; j < 3; ++j) f.put(' ').num(nb.first_midpoint + (nb.so->opposite[3 * t + j] - nb.so->first));
    if (attrs) {
      const uint32_t r = m.tri_region[t];
      f.put(' ').num(r < m.regions.size() ? m.regions[r].attribute : 0.0);
    }
    f.put('\n');
  }
  f.close();
}

void write_poly(const std::string& path, const Mesh& m, const Pslg& in, const Numbering& nb) {
  const int first = nb.first;
  uint64_t nsub = 0;
  for (uint32_t r = 0; r < 4 * m.num_triangles(); ++r)
    if ((r & 3) != 3 && is_subsegment_once(m, r)) ++nsub;
  TextFile f(path);
  // Vertices live in the .node file, as in Triangle's output .poly.
  f.put("0 2 ").num(in.num_point_attrs).put(nb.markers ? " 1\n" : " 0\n");
  f.num(nsub).put(nb.markers ? " 1\n" : " 0\n");
  uint64_t k = 0;
  for (uint32_t r = 0; r < 4 * m.num_triangles(); ++r) {
    if ((r & 3) == 3 || !is_subsegment_once(m, r)) continue;
    f.num(int64_t(k++) + first).put(' ').num(nb.vertex[m.org(r)]).put(' ').num(nb.vertex[m.dst(r)]);
    if (nb.markers) f.put(' ').num(edge_marker(m, r));
    f.put('\n');
  }
  f.num(in.holes.size()).put('\n');
  for (size_t h = 0; h < in.holes.size(); ++h)
    f.num(int64_t(h) + first).put(' ').num(in.holes[h].p.x).put(' ').num(in.holes[h].p.y).put('\n');
  if (!m.regions.empty()) {
    f.num(m.regions.size()).put('\n');
    for (size_t i = 0; i < m.regions.size(); ++i) {
      const Region& g = m.regions[i];
      f.num(int64_t(i) + first).put(' ').num(g.p.x).put(' ').num(g.p.y).put(' ').num(g.attribute).put(' ');
      f.num(g.max_area).put('\n');
    }
  }
  f.close();
}

void write_edge(const std::string& path, const Mesh& m, const Numbering& nb) {
  uint64_t n = 0;
  for (uint32_t r = 0; r < 4 * m.num_triangles(); ++r)
    if ((r & 3) != 3 && first_side(m, r)) ++n;
  TextFile f(path);
  f.num(n).put(nb.markers ? " 1\n" : " 0\n");
  uint64_t k = 0;
  for (uint32_t r = 0; r < 4 * m.num_triangles(); ++r) {
    if ((r & 3) == 3 || !first_side(m, r)) continue;
    f.num(int64_t(k++) + nb.first).put(' ').num(nb.vertex[m.org(r)]).put(' ').num(nb.vertex[m.dst(r)]);
    if (nb.markers) f.put(' ').num(edge_marker(m, r));
    f.put('\n');
  }
  f.close();
}

void write_neigh(const std::string& path, const Mesh& m, int first) {
  TextFile f(path);
  f.num(m.num_triangles()).put(" 3\n");
  for (uint32_t t = 0; t < m.num_triangles(); ++t) {
    f.num(int64_t(t) + first);
    for (int j = 0; j < 3; ++j) {
      // Triangle's neighbour j is opposite vertex j, i.e. across our edge (j+1)%3 = (v[j+1], v[j+2]).
      const uint32_t tw = m.tri_n[3 * t + (j + 1) % 3];
      f.put(' ').num(tw == GDMR_NONE ? int64_t(-1) : int64_t(GDMR_EDGE_TRI(tw)) + first);
    }
    f.put('\n');
  }
  f.close();
}

}  // namespace

std::vector<std::string> write_triangle_files(const std::string& base, const Mesh& m, const Pslg& input,
                                              const TriangleOutputOptions& o) {
  Numbering nb;
  nb.first = o.zero_based ? 0 : input.first_index;
  nb.vertex = vertex_numbers(m, nb.first, o.jettison);
  nb.markers = o.boundary_markers;
  nb.so = o.second_order;
  nb.first_midpoint = nb.first;
  for (int64_t id : nb.vertex) nb.first_midpoint += id >= 0;
  std::vector<std::string> out;
  if (o.write_node) {
    std::vector<double> own;
    if (!o.vertex_attributes) own = vertex_attributes(m, input, nullptr);
    write_node(out.emplace_back(base + ".node"), m, input, nb, o.vertex_attributes ? *o.vertex_attributes : own,
               o.comment);
  }
  if (o.write_ele) write_ele(out.emplace_back(base + ".ele"), m, nb, o.region_attributes, o.comment);
  if (o.write_poly) write_poly(out.emplace_back(base + ".poly"), m, input, nb);
  if (o.write_edges) write_edge(out.emplace_back(base + ".edge"), m, nb);
  if (o.write_neigh) write_neigh(out.emplace_back(base + ".neigh"), m, nb.first);
  return out;
}

}  // namespace gdmr
