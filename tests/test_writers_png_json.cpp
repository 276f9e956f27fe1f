// Writer tests, continued: PNG pictures (decoded by an independent decoder here) and the stats JSON.
#include <zlib.h>

#include "writers_fixture.h"

namespace gdmr {
namespace {

// Its own suite name: gtest needs one fixture class per suite, and the shared fixture is per translation unit.
class PictureAndStatsTest : public WritersTest {};

// ---- PNG ----------------------------------------------------------------------------------------------------

// A decoder for exactly what write_png produces (8-bit palette, one zlib stream, filter 0), checking every CRC
// and (through zlib's inflate) the Adler-32 on the way. Written independently of the encoder.
struct DecodedPng {
  int w = 0, h = 0;
  std::vector<Rgb> pal;
  std::vector<uint8_t> idx;
  Rgb at(int x, int y) const { return pal.at(idx.at(size_t(y) * w + x)); }
};

uint32_t be32(const std::string& s, size_t p) {
  return uint32_t(uint8_t(s[p])) << 24 | uint32_t(uint8_t(s[p + 1])) << 16 | uint32_t(uint8_t(s[p + 2])) << 8 |
         uint8_t(s[p + 3]);
}

uint32_t bitwise_crc(const std::string& s, size_t p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= uint8_t(s[p + i]);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1)));
  }
  return ~c;
}

bool decode_png(const std::string& s, DecodedPng& out, std::string& why) {
  if (s.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return why = "signature", false;
  std::string z;
  bool end = false;
  for (size_t p = 8; p + 12 <= s.size() && !end;) {
    const uint32_t len = be32(s, p);
    const std::string type = s.substr(p + 4, 4);
    if (p + 12 + len > s.size()) return why = "truncated chunk", false;
    if (bitwise_crc(s, p + 4, 4 + len) != be32(s, p + 8 + len)) return why = "crc of " + type, false;
    const std::string data = s.substr(p + 8, len);
    if (type == "IHDR") {
      out.w = int(be32(data, 0)), out.h = int(be32(data, 4));
      if (data[8] != 8 || data[9] != 3 || data[12] != 0) return why = "unexpected IHDR", false;
    } else if (type == "PLTE") {
      for (size_t i = 0; i + 2 < data.size(); i += 3) out.pal.push_back({uint8_t(data[i]), uint8_t(data[i + 1]), uint8_t(data[i + 2])});
    } else if (type == "IDAT") {
      z += data;
    } else if (type == "IEND") {
      end = true;
    }
    p += 12 + len;
  }
  if (!end) return why = "no IEND", false;
  if (z.size() < 6 || ((uint8_t(z[0]) << 8) | uint8_t(z[1])) % 31 != 0) return why = "zlib header", false;
  // zlib's inflate (the encoder deflates through zlib too, but inflate checks the stream and its Adler-32
  // independently of how it was made).
  std::string raw(size_t(out.w + 1) * out.h + 1, '\0');
  uLongf raw_len = static_cast<uLongf>(raw.size());
  if (uncompress(reinterpret_cast<Bytef*>(raw.data()), &raw_len, reinterpret_cast<const Bytef*>(z.data()),
                 static_cast<uLong>(z.size())) != Z_OK)
    return why = "zlib stream", false;
  raw.resize(raw_len);
  if (raw.size() != size_t(out.w + 1) * out.h) return why = "image size", false;
  for (int y = 0; y < out.h; ++y) {
    if (raw[size_t(y) * (out.w + 1)] != 0) return why = "filter byte", false;
    out.idx.insert(out.idx.end(), raw.begin() + size_t(y) * (out.w + 1) + 1, raw.begin() + size_t(y + 1) * (out.w + 1));
  }
  for (uint8_t i : out.idx)
    if (i >= out.pal.size()) return why = "index beyond palette", false;
  return true;
}

TEST_F(PictureAndStatsTest, PngDecodesWithMeshInsideAndBackgroundOutside) {
  // An L-shaped domain over [x0, x0 + 8h]^2 whose upper right quarter is empty.
  Grid g(8, /*skip_quadrant=*/true);
  SvgOptions o;
  o.width_px = 300;
  o.draw_edges = false;
  write_png(path("l.png"), g.m, o);
  DecodedPng img;
  std::string why;
  ASSERT_TRUE(decode_png(slurp(path("l.png")), img, why)) << why;
  EXPECT_EQ(img.w, 300);
  // The frame: margin max(8, w/100) = 8, the square domain fills 284 x 284 pixels.
  const int margin = 8, inner = 284;
  EXPECT_GE(img.h, margin + inner + margin);
  const Rgb white{255, 255, 255}, black{0, 0, 0}, fill = min_angle_colour(45);
  auto world = [&](double u, double v) {  // (u, v) in [0, 1]^2 of the domain -> pixel
    return std::pair<int, int>{margin + int(u * inner), margin + int((1 - v) * inner)};
  };
  auto [ix, iy] = world(0.2, 0.3);
  EXPECT_EQ(img.at(ix, iy), fill);
  auto [ox, oy] = world(0.8, 0.8);  // the missing quarter
  EXPECT_EQ(img.at(ox, oy), white);
  EXPECT_EQ(img.at(2, 2), white);  // margin
  auto [sx, sy] = world(0.3, 0.0);  // bottom side: a segment, drawn black
  bool black_near = false;
  for (int dy = -2; dy <= 2; ++dy) black_near |= img.at(sx, sy + dy) == black;
  EXPECT_TRUE(black_near);
  // Every pixel well inside the lower half is mesh-coloured (no gaps between triangles).
  for (int y = margin + inner / 2 + 3; y < margin + inner - 3; ++y)
    for (int x = margin + 3; x < margin + inner - 3; ++x) ASSERT_EQ(img.at(x, y), fill) << x << "," << y;

  // imagemagick agrees it is a PNG, when it is installed.
  if (std::system("command -v convert >/dev/null 2>&1") == 0) {
    const std::string cmd = "convert '" + path("l.png") + "' info: > '" + path("info.txt") + "' 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << slurp(path("info.txt"));
    EXPECT_NE(slurp(path("info.txt")).find("PNG 300x"), std::string::npos) << slurp(path("info.txt"));
  }
}

TEST_F(PictureAndStatsTest, PngIsCompressed) {
  // A flat-coloured picture compresses far below its raw size (the stored blocks it once used were larger).
  Grid g(8);
  SvgOptions o;
  o.width_px = 800;
  write_png(path("c.png"), g.m, o);
  DecodedPng img;
  std::string why;
  const std::string bytes = slurp(path("c.png"));
  ASSERT_TRUE(decode_png(bytes, img, why)) << why;
  EXPECT_LT(bytes.size() * 10, size_t(img.w) * img.h);
}

TEST_F(PictureAndStatsTest, PngOfSubPixelTrianglesHasNoGaps) {
  // 60 x 60 cells on 100 pixels: every triangle is smaller than a pixel, the fill must still be solid.
  Grid g(60);
  SvgOptions o;
  o.width_px = 100;
  o.legend = false;
  write_png(path("fine.png"), g.m, o);
  DecodedPng img;
  std::string why;
  ASSERT_TRUE(decode_png(slurp(path("fine.png")), img, why)) << why;
  const int margin = 8, inner = 84;
  EXPECT_EQ(img.h, margin + inner + margin);
  const Rgb fill = min_angle_colour(45);
  for (int y = margin + 3; y < margin + inner - 3; ++y)
    for (int x = margin + 3; x < margin + inner - 3; ++x) ASSERT_EQ(img.at(x, y), fill) << x << "," << y;
}

TEST_F(PictureAndStatsTest, PngDrawsEdgesOfLargeTriangles) {
  Square s;
  SvgOptions o;
  o.width_px = 200;
  o.legend = false;
  write_png(path("sq.png"), s.m, o);
  DecodedPng img;
  std::string why;
  ASSERT_TRUE(decode_png(slurp(path("sq.png")), img, why)) << why;
  // Along the diagonal (an interior edge) pixels are darker than the fill; off it they are the fill.
  const int margin = 8, inner = 184;
  const Rgb fill = min_angle_colour(45);
  const int c = margin + inner / 2;
  const Rgb on = img.at(c - 1, c);  // centre (99.5, 100.5): on the diagonal x + y = 200
  EXPECT_LT(int(on.r) + on.g + on.b, int(fill.r) + fill.g + fill.b);
  EXPECT_EQ(img.at(c + 20, c), fill);
}

// ---- stats JSON ---------------------------------------------------------------------------------------------

// A strict little JSON validator (RFC 8259 grammar, no extensions): enough to prove the file parses.
struct JsonCheck {
  const std::string& s;
  size_t p = 0;
  void ws() {
    while (p < s.size() && (s[p] == ' ' || s[p] == '\n' || s[p] == '\t' || s[p] == '\r')) ++p;
  }
  bool lit(const char* w) {
    const size_t n = std::strlen(w);
    if (s.compare(p, n, w) != 0) return false;
    p += n;
    return true;
  }
  bool str() {
    if (s[p] != '"') return false;
    for (++p; p < s.size(); ++p) {
      const unsigned char c = s[p];
      if (c == '"') return ++p, true;
      if (c < 0x20) return false;
      if (c == '\\') {
        ++p;
        if (p >= s.size() || std::string("\"\\/bfnrtu").find(s[p]) == std::string::npos) return false;
        if (s[p] == 'u') {
          for (int k = 0; k < 4; ++k)
            if (!std::isxdigit(static_cast<unsigned char>(s[++p]))) return false;
        }
      }
    }
    return false;
  }
  bool num() {
    const size_t b = p;
    if (s[p] == '-') ++p;
    if (p < s.size() && s[p] == '0') ++p;
    else if (p < s.size() && std::isdigit(static_cast<unsigned char>(s[p])))
      while (p < s.size() && std::isdigit(static_cast<unsigned char>(s[p]))) ++p;
    else return false;
    if (p < s.size() && s[p] == '.') {
      if (!std::isdigit(static_cast<unsigned char>(s[++p]))) return false;
      while (p < s.size() && std::isdigit(static_cast<unsigned char>(s[p]))) ++p;
    }
    if (p < s.size() && (s[p] == 'e' || s[p] == 'E')) {
      ++p;
      if (s[p] == '+' || s[p] == '-') ++p;
      if (!std::isdigit(static_cast<unsigned char>(s[p]))) return false;
      while (p < s.size() && std::isdigit(static_cast<unsigned char>(s[p]))) ++p;
    }
    return p > b;
  }
  bool value() {
    ws();
    if (p >= s.size()) return false;
    bool ok;
    if (s[p] == '{') {
      ++p, ws();
      ok = true;
      if (s[p] == '}') ++p;
      else
        for (;;) {
          ws();
          if (!str()) return false;
          ws();
          if (s[p++] != ':' || !value()) return false;
          ws();
          if (s[p] == ',') { ++p; continue; }
          if (s[p++] != '}') return false;
          break;
        }
    } else if (s[p] == '[') {
      ++p, ws();
      ok = true;
      if (s[p] == ']') ++p;
      else
        for (;;) {
          if (!value()) return false;
          ws();
          if (s[p] == ',') { ++p; continue; }
          if (s[p++] != ']') return false;
          break;
        }
    } else if (s[p] == '"') {
      ok = str();
    } else {
      ok = lit("true") || lit("false") || lit("null") || num();
    }
    ws();
    return ok;
  }
  bool document() { return value() && p == s.size(); }
};

TEST_F(PictureAndStatsTest, StatsJsonIsValidAndComplete) {
  Grid g(4);
  RefineReport r;
  r.stop = StopReason::kSteinerCap;
  r.stop_message = "cap \"-S\" reached\n\tafter\x01 tab";
  r.iterations = 2;
  r.steiner_points = 7;
  r.seconds_total = 0.25;
  IterationStats a;
  a.iteration = 0;
  a.segment_phase = true;
  a.candidates = 5, a.winners = 3, a.flips = 4, a.triangles = 20, a.poor = 2, a.worst_ratio = 1.5;
  IterationStats b = a;
  b.iteration = 1;
  b.segment_phase = false;
  b.worst_ratio = std::numeric_limits<double>::quiet_NaN();
  b.seconds_flip = std::numeric_limits<double>::infinity();
  r.per_iteration = {a, b};
  RefineOptions o;
  o.quality = true;
  write_stats_json(path("s.json"), g.m, r, o, "cpu", "in\\dir/\"x\".poly", 0.5, 0.125, 0.0625);
  const std::string s = slurp(path("s.json"));
  JsonCheck check{s};
  EXPECT_TRUE(check.document()) << "invalid JSON near byte " << check.p << ":\n" << s;
  EXPECT_EQ(s.find("nan"), std::string::npos);
  EXPECT_EQ(s.find("inf"), std::string::npos);
  EXPECT_NE(s.find("\"stop\": \"steiner-cap\""), std::string::npos);
  EXPECT_NE(s.find("\\\"-S\\\" reached\\n\\tafter\\u0001 tab"), std::string::npos);
  EXPECT_NE(s.find("\"input\": \"in\\\\dir/\\\"x\\\".poly\""), std::string::npos);
  EXPECT_NE(s.find("\"triangles\": 32"), std::string::npos);
  EXPECT_NE(s.find("\"vertices\": " + std::to_string(g.m.num_vertices())), std::string::npos);
  EXPECT_NE(s.find("\"subsegments\": 16"), std::string::npos);
  EXPECT_NE(s.find("\"worst_ratio\": null"), std::string::npos);
  EXPECT_NE(s.find("\"seconds_flip\": null"), std::string::npos);
  EXPECT_NE(s.find("\"triangulate\": 0.125"), std::string::npos);
  EXPECT_EQ(count(s, "\"segment_phase\""), 2u);
  // All 32 triangles have a 45-degree smallest angle: bin [40, 50).
  std::string compact;
  for (char c : s)
    if (c != ' ' && c != '\n') compact += c;
  EXPECT_NE(compact.find("\"min_angle_histogram\":[0,0,0,0,32,0]"), std::string::npos) << compact;
  const std::string key = "\"quality\":{\"min_angle_deg\":";
  const size_t at = compact.find(key);
  ASSERT_NE(at, std::string::npos) << compact;
  EXPECT_NEAR(std::stod(compact.substr(at + key.size())), 45.0, 1e-9);

  // An empty mesh still gives valid JSON (its measures are null).
  write_stats_json(path("e.json"), Mesh{}, RefineReport{}, o, "cpu", "", 0, 0, 0);
  const std::string e = slurp(path("e.json"));
  JsonCheck check_e{e};
  EXPECT_TRUE(check_e.document()) << e;
  EXPECT_NE(e.find("\"mean_quality\": null"), std::string::npos);
}

TEST_F(PictureAndStatsTest, UnwritablePathIsAnInputError) {
  Square s;
  EXPECT_THROW(write_triangle_files(path("no/such/dir/x"), s.m, s.in, {}), InputError);
  EXPECT_THROW(write_vtu(path("no/such/dir/x.vtu"), s.m, nullptr), InputError);
  EXPECT_THROW(write_png(path("no/such/dir/x.png"), s.m, {}), InputError);
}

}  // namespace
}  // namespace gdmr
