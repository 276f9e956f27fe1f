#include "io/vtu_writer.h"

#include <zlib.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "core/geometry.h"
#include "io/boundary_markers.h"
#include "io/triangle_writer.h"

namespace gdmr {

namespace {

double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

int kind_code(const Mesh& m, uint32_t v) {
  const uint32_t k = m.vert_kind[v];
  if (k == GDMR_VERT_INPUT) return 0;
  return k == GDMR_VERT_FREE ? 2 : 1;
}

// One array's values in memory, little-endian as the file wants them (x86 and ARM hosts are little-endian).
template <class T>
std::vector<uint8_t> bytes_of(const std::vector<T>& v) {
  std::vector<uint8_t> b(v.size() * sizeof(T));
  if (!b.empty()) std::memcpy(b.data(), v.data(), b.size());
  return b;
}

// VTK's compressed layout: a UInt64 header [blocks, block size, size of the last block (0: full), compressed
// size of each block], then the zlib streams of the blocks, back to back. Blocks are independent, so they are
// compressed on all cores (a 1.5M-triangle mesh holds about 130 MB of arrays).
std::vector<uint8_t> compress_blocks(const std::vector<uint8_t>& raw) {
  constexpr size_t kBlock = size_t(1) << 20;
  const size_t nblocks = (raw.size() + kBlock - 1) / kBlock;
  std::vector<std::vector<uint8_t>> z(nblocks);
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  auto work = [&] {
    for (size_t b; (b = next++) < nblocks;) {
      const size_t n = std::min(kBlock, raw.size() - b * kBlock);
      uLongf len = compressBound(static_cast<uLong>(n));
      z[b].resize(len);
      // Level 1: the arrays of a mesh compress well even at the fastest level, and big meshes stay quick to write.
      if (compress2(z[b].data(), &len, raw.data() + b * kBlock, static_cast<uLong>(n), 1) != Z_OK) failed = true;
      z[b].resize(len);
    }
  };
  const size_t threads = std::min<size_t>(nblocks, std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (size_t i = 1; i < threads; ++i) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failed) throw std::runtime_error("zlib compression failed");
  std::vector<uint64_t> header = {nblocks, kBlock, raw.size() % kBlock};
  for (const auto& b : z) header.push_back(b.size());
  std::vector<uint8_t> out = bytes_of(header);
  for (const auto& b : z) out.insert(out.end(), b.begin(), b.end());
  return out;
}

// Writes the XML as it goes; in binary mode each DataArray refers by offset to its compressed blob, which goes
// into the appended section at the end.
class ArrayWriter {
 public:
  ArrayWriter(TextFile& f, bool ascii) : f_(f), ascii_(ascii) {}

  template <class T>
  void array(const char* type, const char* name, int components, const std::vector<T>& v) {
    f_.put("<DataArray type=\"").put(type, std::strlen(type)).put("\" Name=\"").put(name, std::strlen(name));
    f_.put('"');
    if (components != 1) f_.put(" NumberOfComponents=\"").num(components).put('"');
    if (!ascii_) {
      f_.put(" format=\"appended\" offset=\"").num(offset_).put("\"/>\n");
      blobs_.push_back(compress_blocks(bytes_of(v)));
      offset_ += blobs_.back().size();
      return;
    }
    f_.put(" format=\"ascii\">\n");
    for (size_t i = 0; i < v.size(); ++i) f_.num(v[i]).put(i % 12 == 11 ? '\n' : ' ');
    f_.put("\n</DataArray>\n");
  }

  void appended() {
    if (ascii_) return;
    f_.put("<AppendedData encoding=\"raw\">\n_");
    for (const auto& b : blobs_) f_.put(reinterpret_cast<const char*>(b.data()), b.size());
    f_.put("\n</AppendedData>\n");
  }

 private:
  TextFile& f_;
  bool ascii_;
  uint64_t offset_ = 0;
  std::vector<std::vector<uint8_t>> blobs_;
};

}  // namespace

void write_vtu(const std::string& path, const Mesh& m, const Pslg* input, const VtuOptions& o) {
  const SecondOrderNodes* so = o.second_order;
  const uint32_t nv = m.num_vertices(), nt = m.num_triangles();
  const size_t nodes = nv + (so ? so->points.size() : 0);
  TextFile f(path);
  f.put("<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\"");
  if (!o.ascii) f.put(" compressor=\"vtkZLibDataCompressor\"");
  f.put(">\n<UnstructuredGrid>\n");
  f.put("<Piece NumberOfPoints=\"").num(nodes).put("\" NumberOfCells=\"").num(nt).put("\">\n");
  ArrayWriter w(f, o.ascii);

  f.put("<PointData Scalars=\"marker\">\n");
  {
    std::vector<int32_t> marker(nodes), kind(nodes);
    const std::vector<int> vm = vertex_markers(m, input);
    for (uint32_t v = 0; v < nv; ++v) marker[v] = vm[v], kind[v] = kind_code(m, v);
    for (size_t i = nv; i < nodes; ++i) marker[i] = edge_marker(m, so->edge[i - nv]), kind[i] = 3;
    w.array("Int32", "marker", 1, marker);
    w.array("Int32", "kind", 1, kind);
  }
  if (o.vertex_attributes && o.num_attributes > 0) {
    const int na = o.num_attributes;
    const std::vector<double>& va = *o.vertex_attributes;
    const std::vector<double> mid = so ? midpoint_attributes(m, *so, va, na) : std::vector<double>();
    for (int j = 0; j < na; ++j) {
      std::vector<double> a(nodes);
      for (uint32_t v = 0; v < nv; ++v) a[v] = va[size_t(v) * na + j];
      for (size_t i = nv; i < nodes; ++i) a[i] = mid[(i - nv) * na + j];
      w.array("Float64", ("attribute_" + std::to_string(j)).c_str(), 1, a);
    }
  }
  f.put("</PointData>\n");

  f.put("<CellData Scalars=\"quality\">\n");
  {
    std::vector<double> quality(nt), min_angle(nt), area(nt), region(nt);
    for (uint32_t t = 0; t < nt; ++t) {
      const TriangleShape s = shape(m.points[m.tri_v[3 * t]], m.points[m.tri_v[3 * t + 1]], m.points[m.tri_v[3 * t + 2]]);
      quality[t] = finite_or_zero(s.quality());
      min_angle[t] = s.area != 0 ? finite_or_zero(s.min_angle_deg()) : 0.0;
      // The area makes an -a bound visible (threshold on it in ParaView); signed, so an inverted triangle shows.
      area[t] = finite_or_zero(s.area);
      const uint32_t r = m.tri_region[t];
      region[t] = r < m.regions.size() ? m.regions[r].attribute : 0.0;
    }
    w.array("Float64", "quality", 1, quality);
    w.array("Float64", "min_angle", 1, min_angle);
    w.array("Float64", "area", 1, area);
    w.array("Float64", "region", 1, region);
  }
  f.put("</CellData>\n");

  f.put("<Points>\n");
  {
    std::vector<double> xyz(3 * nodes, 0.0);
    for (size_t v = 0; v < nodes; ++v) {
      const Vec2 p = v < nv ? m.points[v] : so->points[v - nv];
      xyz[3 * v] = p.x, xyz[3 * v + 1] = p.y;
    }
    w.array("Float64", "Points", 3, xyz);
  }
  f.put("</Points>\n");

  f.put("<Cells>\n");
  {
    const int per = so ? 6 : 3;
    std::vector<int64_t> conn(size_t(per) * nt), offsets(nt);
    for (uint32_t t = 0; t < nt; ++t) {
      for (uint32_t i = 0; i < 3; ++i) conn[size_t(per) * t + i] = m.tri_v[3 * t + i];
      if (so)
        for (uint32_t i = 0; i < 3; ++i) conn[size_t(per) * t + 3 + i] = so->on_edge(t, i);
      offsets[t] = int64_t(per) * (int64_t(t) + 1);
    }
    w.array("Int64", "connectivity", 1, conn);
    w.array("Int64", "offsets", 1, offsets);
    w.array("UInt8", "types", 1, std::vector<uint8_t>(nt, so ? 22 : 5));
  }
  f.put("</Cells>\n</Piece>\n</UnstructuredGrid>\n");
  w.appended();
  f.put("</VTKFile>\n");
  f.close();
}

}  // namespace gdmr
