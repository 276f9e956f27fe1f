#include "io/svg_writer.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "core/error.h"
#include "core/geometry.h"
#include "io/triangle_writer.h"

namespace gdmr {

// ---- colour ramp -----------------------------------------------------------------------------------------------

Rgb min_angle_colour(double deg) {
  // Stops every 10 degrees (after ColorBrewer's RdYlGn, ending in blue so "good" reads cool).
  static constexpr std::array<Rgb, 7> stop = {{{165, 0, 38},
                                               {215, 48, 39},
                                               {244, 109, 67},
                                               {254, 224, 139},
                                               {166, 217, 106},
                                               {26, 152, 80},
                                               {44, 123, 182}}};
  if (!(deg > 0)) return stop[0];  // also NaN
  if (deg >= 60) return stop[6];
  const double u = deg / 10;
  const int i = static_cast<int>(u);
  const double f = u - i;
  auto mix = [f](uint8_t a, uint8_t b) { return static_cast<uint8_t>(std::lround(a + (b - a) * f)); };
  return {mix(stop[i].r, stop[i + 1].r), mix(stop[i].g, stop[i + 1].g), mix(stop[i].b, stop[i + 1].b)};
}

namespace {

double tri_min_angle(const Mesh& m, uint32_t t) {
  return shape(m.points[m.tri_v[3 * t]], m.points[m.tri_v[3 * t + 1]], m.points[m.tri_v[3 * t + 2]])
      .min_angle_deg();
}

// Every subsegment once (the side with the smaller edge reference speaks for a shared one).
template <class F>
void for_each_subsegment(const Mesh& m, F&& f) {
  for (uint32_t t = 0; t < m.num_triangles(); ++t)
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t ref = GDMR_EDGE_REF(t, i), tw = m.tri_n[3 * t + i];
      if (m.tri_seg[3 * t + i] != GDMR_NONE && (tw == GDMR_NONE || ref < tw || m.seg(tw) == GDMR_NONE))
        f(m.points[m.org(ref)], m.points[m.dst(ref)]);
    }
}

// Where world coordinates land in the picture; shared by both renderings so they agree pixel for pixel.
struct Frame {
  int width = 0, height = 0;   // whole picture
  int margin = 0;
  int legend_top = 0, legend_h = 0;
  double minx = 0, maxy = 0, scale = 1, ox = 0, oy = 0;
  double domain_area_px = 0;   // bounding box area on screen

  Frame(const Mesh& m, const SvgOptions& o) {
    width = std::max(64, o.width_px);
    margin = std::max(8, width / 100);
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    auto grow = [&](Vec2 p) {
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    };
    // Only vertices of triangles count: stray unused points (in holes, duplicates) must not shrink the mesh.
    for (uint32_t v : m.tri_v) grow(m.points[v]);
    if (m.tri_v.empty())
      for (Vec2 p : m.points) grow(p);
    if (!(x1 >= x0 && y1 >= y0)) x0 = y0 = 0, x1 = y1 = 1;
    const double dx = std::max(x1 - x0, 1e-300), dy = std::max(y1 - y0, 1e-300);
    const double inner_w = width - 2 * margin, max_inner_h = 2.0 * width - 2 * margin;
    scale = std::min(inner_w / dx, max_inner_h / dy);
    if (x1 - x0 == 0 && y1 - y0 == 0) scale = 1;
    // The tolerance keeps a square domain square when dx and dy differ in their last bits.
    const int inner_h = std::max(1, static_cast<int>(std::ceil(dy * scale - 1e-6)));
    minx = x0, maxy = y1;
    ox = margin + (inner_w - dx * scale) / 2;  // centre a tall domain horizontally
    oy = margin;
    legend_h = o.legend ? std::max(40, width / 30) : 0;
    legend_top = margin + inner_h + margin / 2;
    height = margin + inner_h + margin + legend_h;
    domain_area_px = dx * dy * scale * scale;
  }
  double px(double x) const { return ox + (x - minx) * scale; }
  double py(double y) const { return oy + (maxy - y) * scale; }
  // Legend bar geometry.
  int bar_x() const { return margin; }
  int bar_w() const { return std::min(width - 2 * margin, std::max(240, width / 3)); }
  int bar_h() const { return std::max(10, legend_h / 3); }
};

// ---- SVG --------------------------------------------------------------------------------------------------------

void fixed2(TextFile& f, double v) {
  char b[48];
  const auto r = std::to_chars(b, b + sizeof b, std::isfinite(v) ? v : 0.0, std::chars_format::fixed, 2);
  f.put(b, static_cast<size_t>(r.ptr - b));
}

void hex_colour(TextFile& f, Rgb c) {
  static const char* hex = "0123456789abcdef";
  const char s[7] = {'#', hex[c.r >> 4], hex[c.r & 15], hex[c.g >> 4], hex[c.g & 15], hex[c.b >> 4], hex[c.b & 15]};
  f.put(s, 7);
}

}  // namespace

void write_svg(const std::string& path, const Mesh& m, const SvgOptions& o) {
  const Frame fr(m, o);
  const uint32_t nt = m.num_triangles();
  const bool strokes = o.draw_edges && nt <= 200000 && (nt == 0 || fr.domain_area_px / nt >= 6);
  TextFile f(path);
  f.put("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"").num(fr.width).put("\" height=\"").num(fr.height);
  f.put("\" viewBox=\"0 0 ").num(fr.width).put(' ').num(fr.height).put("\">\n");
  f.put("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
  if (strokes)
    f.put("<g stroke=\"#303030\" stroke-width=\"0.4\" stroke-linejoin=\"round\">\n");
  else
    f.put("<g stroke=\"none\">\n");
  for (uint32_t t = 0; t < nt; ++t) {
    f.put("<polygon points=\"");
    for (int i = 0; i < 3; ++i) {
      const Vec2 p = m.points[m.tri_v[3 * t + i]];
      if (i) f.put(' ');
      fixed2(f, fr.px(p.x));
      f.put(',');
      fixed2(f, fr.py(p.y));
    }
    f.put("\" fill=\"");
    hex_colour(f, min_angle_colour(tri_min_angle(m, t)));
    f.put("\"/>\n");
  }
  f.put("</g>\n");

  // Subsegments as one path: far smaller than a <line> each.
  f.put("<path fill=\"none\" stroke=\"black\" stroke-linecap=\"round\" stroke-width=\"");
  fixed2(f, std::max(1.5, fr.width / 800.0));
  f.put("\" d=\"");
  for_each_subsegment(m, [&](Vec2 a, Vec2 b) {
    f.put('M');
    fixed2(f, fr.px(a.x));
    f.put(' ');
    fixed2(f, fr.py(a.y));
    f.put('L');
    fixed2(f, fr.px(b.x));
    f.put(' ');
    fixed2(f, fr.py(b.y));
  });
  f.put("\"/>\n");

  if (o.legend) {
    const int bx = fr.bar_x(), bw = fr.bar_w(), bh = fr.bar_h(), by = fr.legend_top;
    f.put("<defs><linearGradient id=\"ramp\" x1=\"0\" x2=\"1\" y1=\"0\" y2=\"0\">");
    for (int d = 0; d <= 60; d += 5) {
      f.put("<stop offset=\"");
      fixed2(f, d / 60.0);
      f.put("\" stop-color=\"");
      hex_colour(f, min_angle_colour(d));
      f.put("\"/>");
    }
    f.put("</linearGradient></defs>\n");
    f.put("<rect x=\"").num(bx).put("\" y=\"").num(by).put("\" width=\"").num(bw).put("\" height=\"").num(bh);
    f.put("\" fill=\"url(#ramp)\" stroke=\"black\" stroke-width=\"1\"/>\n");
    const int font = std::max(10, bh);
    f.put("<g font-family=\"sans-serif\" font-size=\"").num(font).put("\" text-anchor=\"middle\">\n");
    for (int d = 0; d <= 60; d += 10) {
      const double x = bx + bw * d / 60.0;
      f.put("<text x=\"");
      fixed2(f, x);
      f.put("\" y=\"").num(by + bh + font).put("\">").num(d).put("\xC2\xB0</text>\n");
    }
    f.put("<text x=\"").num(bx + bw + 8).put("\" y=\"").num(by + bh).put("\" text-anchor=\"start\">");
    f.put("smallest angle</text>\n</g>\n");
  }
  f.put("</svg>\n");
  f.close();
}

// ---- PNG: rasteriser ------------------------------------------------------------------------------------------

namespace {

// Palette layout: background, black, then the ramp in 0.5-degree steps, then the same ramp darkened for edges.
constexpr uint8_t kBackground = 0, kBlack = 1, kRampBase = 2;
constexpr int kRampSteps = 121;  // 0, 0.5, ..., 60 degrees
constexpr uint8_t kDarkBase = kRampBase + kRampSteps;
constexpr int kPaletteSize = kDarkBase + kRampSteps;
static_assert(kPaletteSize <= 256);

std::vector<Rgb> palette() {
  std::vector<Rgb> p(kPaletteSize);
  p[kBackground] = {255, 255, 255};
  p[kBlack] = {0, 0, 0};
  for (int i = 0; i < kRampSteps; ++i) {
    const Rgb c = min_angle_colour(i * 0.5);
    p[kRampBase + i] = c;
    p[kDarkBase + i] = {static_cast<uint8_t>(c.r * 2 / 5), static_cast<uint8_t>(c.g * 2 / 5),
                        static_cast<uint8_t>(c.b * 2 / 5)};
  }
  return p;
}

int ramp_index(double deg) {
  if (!(deg > 0)) return 0;
  return std::min(kRampSteps - 1, static_cast<int>(std::lround(deg * 2)));
}

struct Image {
  int w, h;
  std::vector<uint8_t> px;
  Image(int w_, int h_) : w(w_), h(h_), px(size_t(w_) * h_, kBackground) {}
  void set(int x, int y, uint8_t c) {
    if (x >= 0 && y >= 0 && x < w && y < h) px[size_t(y) * w + x] = c;
  }
};

// Fills triangle t. Vertices are snapped to 1/256 pixel and the edge functions evaluated exactly in integers, at
// pixel centres, inclusive of edges: the two triangles sharing an edge compute the same function (negated), so
// no pixel centre inside a tiled domain is missed.
void fill_triangle(Image& img, const Frame& fr, const Mesh& m, uint32_t t, bool edges) {
  constexpr int64_t kSub = 256;
  int64_t X[3], Y[3];
  double fx[3], fy[3];
  for (int i = 0; i < 3; ++i) {
    const Vec2 p = m.points[m.tri_v[3 * t + i]];
    fx[i] = fr.px(p.x), fy[i] = fr.py(p.y);
    X[i] = std::llround(fx[i] * kSub), Y[i] = std::llround(fy[i] * kSub);
  }
  // The y flip turns counter-clockwise into clockwise: in pixel space a well-shaped triangle has negative area.
  // Positive or zero means snapping folded a sliver over; its neighbours cover the spot.
  int64_t area2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
  if (area2 >= 0) return;
  std::swap(X[1], X[2]), std::swap(Y[1], Y[2]), std::swap(fx[1], fx[2]), std::swap(fy[1], fy[2]);
  area2 = -area2;

  const int x0 = std::max<int64_t>(0, std::min({X[0], X[1], X[2]}) / kSub);
  const int x1 = std::min<int64_t>(img.w - 1, std::max({X[0], X[1], X[2]}) / kSub);
  const int y0 = std::max<int64_t>(0, std::min({Y[0], Y[1], Y[2]}) / kSub);
  const int y1 = std::min<int64_t>(img.h - 1, std::max({Y[0], Y[1], Y[2]}) / kSub);
  if (x0 > x1 || y0 > y1) return;

  const uint8_t fill = static_cast<uint8_t>(kRampBase + ramp_index(tri_min_angle(m, t)));
  // Edge lines only where the triangle is big enough on screen for them to read as lines, not as a dark blob.
  double inv_len[3];
  bool draw_edges = false;
  if (edges) {
    double perim = 0;
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      const double len = std::hypot(double(X[j] - X[i]), double(Y[j] - Y[i]));
      inv_len[i] = len > 0 ? 1.0 / len : 0;
      perim += len;
    }
    draw_edges = perim > 0 && double(area2) / perim >= 2.0 * kSub;  // inradius = 2A / perimeter, A = area2 / 2
  }
  const uint8_t dark = static_cast<uint8_t>(fill - kRampBase + kDarkBase);
  constexpr double kHalfLine = 0.45 * kSub;  // each side darkens centres within 0.45 px: ~1 px lines

  // Edge function of edge i (vertex i to i+1) at P: cross(V[i+1] - V[i], P - V[i]), positive inside.
  int64_t A[3], B[3], C[3];
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    A[i] = Y[i] - Y[j];
    B[i] = X[j] - X[i];
    C[i] = -(A[i] * X[i] + B[i] * Y[i]);
  }
  for (int y = y0; y <= y1; ++y) {
    const int64_t cy = int64_t(y) * kSub + kSub / 2;
    int64_t w[3];
    const int64_t cx0 = int64_t(x0) * kSub + kSub / 2;
    for (int i = 0; i < 3; ++i) w[i] = A[i] * cx0 + B[i] * cy + C[i];
    uint8_t* row = img.px.data() + size_t(y) * img.w;
    for (int x = x0; x <= x1; ++x) {
      if (w[0] >= 0 && w[1] >= 0 && w[2] >= 0) {
        uint8_t c = fill;
        if (draw_edges &&
            std::min({w[0] * inv_len[0], w[1] * inv_len[1], w[2] * inv_len[2]}) < kHalfLine)
          c = dark;
        row[x] = c;
      }
      for (int i = 0; i < 3; ++i) w[i] += A[i] * kSub;
    }
  }
}

// A thick line: square stamps every half pixel along it.
void thick_line(Image& img, double ax, double ay, double bx, double by, int thickness) {
  const double len = std::hypot(bx - ax, by - ay);
  if (!std::isfinite(len)) return;
  const int steps = static_cast<int>(std::ceil(len * 2)) + 1;
  for (int s = 0; s <= steps; ++s) {
    const double u = double(s) / steps;
    const double cx = ax + (bx - ax) * u, cy = ay + (by - ay) * u;
    const int x0 = static_cast<int>(std::lround(cx - thickness / 2.0));
    const int y0 = static_cast<int>(std::lround(cy - thickness / 2.0));
    for (int dy = 0; dy < thickness; ++dy)
      for (int dx = 0; dx < thickness; ++dx) img.set(x0 + dx, y0 + dy, kBlack);
  }
}

// 3x5 glyphs for the legend: digits, then the degree sign. Each row is 3 bits, most significant = left.
constexpr uint8_t kGlyphs[11][5] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1}, {7, 4, 7, 1, 7},
    {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}, {2, 5, 2, 0, 0}};

void glyph(Image& img, int g, int x, int y, int k) {
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 3; ++c)
      if (kGlyphs[g][r] & (4 >> c))
        for (int dy = 0; dy < k; ++dy)
          for (int dx = 0; dx < k; ++dx) img.set(x + c * k + dx, y + r * k + dy, kBlack);
}

void legend(Image& img, const Frame& fr) {
  const int bx = fr.bar_x(), bw = fr.bar_w(), bh = fr.bar_h(), by = fr.legend_top;
  for (int x = 0; x < bw; ++x) {
    const uint8_t c = static_cast<uint8_t>(kRampBase + ramp_index(60.0 * (x + 0.5) / bw));
    for (int y = 0; y < bh; ++y) img.set(bx + x, by + y, c);
  }
  for (int x = -1; x <= bw; ++x) img.set(bx + x, by - 1, kBlack), img.set(bx + x, by + bh, kBlack);
  for (int y = -1; y <= bh; ++y) img.set(bx - 1, by + y, kBlack), img.set(bx + bw, by + y, kBlack);
  const int k = std::max(2, fr.width / 800);  // glyph scale
  for (int d = 0; d <= 60; d += 10) {
    const int tx = bx + static_cast<int>(std::lround(bw * d / 60.0));
    for (int y = 0; y < 4; ++y) img.set(tx, by + bh + 1 + y, kBlack);
    const int digits = d < 10 ? 1 : 2;
    const int text_w = (digits + 1) * 4 * k;
    int x = tx - text_w / 2;
    const int y = by + bh + 6;
    if (d >= 10) glyph(img, d / 10, x, y, k), x += 4 * k;
    glyph(img, d % 10, x, y, k), x += 4 * k;
    glyph(img, 10, x, y, k);
  }
}

// ---- PNG: encoder -------------------------------------------------------------------------------------------

uint32_t crc32(const uint8_t* p, size_t n, uint32_t crc = 0) {
  static const auto table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

void be32(std::vector<uint8_t>& o, uint32_t v) {
  o.insert(o.end(), {uint8_t(v >> 24), uint8_t(v >> 16), uint8_t(v >> 8), uint8_t(v)});
}

void chunk(std::vector<uint8_t>& out, const char type[4], const std::vector<uint8_t>& data) {
  be32(out, static_cast<uint32_t>(data.size()));
  const size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  be32(out, crc32(out.data() + start, out.size() - start));
}

std::vector<uint8_t> encode_png(const Image& img, const std::vector<Rgb>& pal) {
  std::vector<uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<uint8_t> ihdr;
  be32(ihdr, img.w);
  be32(ihdr, img.h);
  ihdr.insert(ihdr.end(), {8, 3, 0, 0, 0});  // 8-bit, palette, deflate, adaptive filters, no interlace
  chunk(out, "IHDR", ihdr);
  std::vector<uint8_t> plte;
  for (Rgb c : pal) plte.insert(plte.end(), {c.r, c.g, c.b});
  chunk(out, "PLTE", plte);

  // Scanlines, each behind filter byte 0 (none).
  std::vector<uint8_t> raw;
  raw.reserve((size_t(img.w) + 1) * img.h);
  for (int y = 0; y < img.h; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), img.px.begin() + size_t(y) * img.w, img.px.begin() + size_t(y + 1) * img.w);
  }
  // Deflate through zlib. The default level: a picture is written once and the palette image (flat colours,
  // long runs) shrinks a lot: Lake Superior at -q30a0.08 (1600 px) from 1.37 MB (stored blocks) to 0.45 MB.
  uLongf len = compressBound(static_cast<uLong>(raw.size()));
  std::vector<uint8_t> z(len);
  if (compress2(z.data(), &len, raw.data(), static_cast<uLong>(raw.size()), Z_DEFAULT_COMPRESSION) != Z_OK)
    throw std::runtime_error("zlib compression of the PNG failed");
  z.resize(len);
  chunk(out, "IDAT", z);
  chunk(out, "IEND", {});
  return out;
}

}  // namespace

void write_png(const std::string& path, const Mesh& m, const SvgOptions& o) {
  const Frame fr(m, o);
  Image img(fr.width, fr.height);
  for (uint32_t t = 0; t < m.num_triangles(); ++t) fill_triangle(img, fr, m, t, o.draw_edges);
  const int thick = std::max(2, fr.width / 800);
  for_each_subsegment(m, [&](Vec2 a, Vec2 b) { thick_line(img, fr.px(a.x), fr.py(a.y), fr.px(b.x), fr.py(b.y), thick); });
  if (o.legend) legend(img, fr);

  const std::vector<uint8_t> bytes = encode_png(img, palette());
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw InputError(path + ": cannot open for writing: " + std::strerror(errno));
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !ok) throw InputError(path + ": write failed: " + std::strerror(errno));
}

}  // namespace gdmr
