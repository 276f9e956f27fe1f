#include "io/poly_reader.h"

#include <sys/stat.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace gdmr {
namespace {

// The whole file in memory: one read is far faster than line-by-line stdio, and lets count checks compare
// against the bytes that are left.
std::string slurp(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path + ": cannot open: " + std::strerror(errno));
  // Read straight into the string: the size from fstat when it is a regular file, growing for pipes.
  std::string data;
  struct stat st {};
  size_t cap = fstat(fileno(f), &st) == 0 && st.st_size > 0 ? static_cast<size_t>(st.st_size) + 1 : size_t{1} << 16;
  size_t len = 0;
  for (;;) {
    data.resize(cap);
    const size_t want = cap - len;
    const size_t got = std::fread(data.data() + len, 1, want, f);
    len += got;
    if (got < want) break;
    cap *= 2;
  }
  data.resize(len);
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) throw InputError(path + ": cannot read: " + std::strerror(err));
  return data;
}

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && std::string_view(s).substr(s.size() - suffix.size()) == suffix;
}

constexpr bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Walks the significant lines of a file (comments stripped, blank lines skipped) and splits them into fields.
class Lines {
 public:
  Lines(std::string path, std::string data) : path_(std::move(path)), data_(std::move(data)) {
    // The number of the file's last line, for "file ends after ..." messages.
    for (char c : data_) last_line_ += c == '\n';
    if (!data_.empty() && data_.back() != '\n') ++last_line_;
  }

  // Advances to the next line that has at least one field; false at the end of the file.
  bool next() {
    const char* const end = data_.data() + data_.size();
    while (pos_ < data_.size()) {
      const char* p = data_.data() + pos_;
      const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
      const char* eol = nl ? nl : end;
      pos_ = static_cast<size_t>(eol - data_.data()) + (nl ? 1 : 0);
      ++line_;
      if (const void* hash = std::memchr(p, '#', static_cast<size_t>(eol - p))) eol = static_cast<const char*>(hash);
      fields_.clear();
      while (p < eol) {
        while (p < eol && is_blank(*p)) ++p;
        const char* start = p;
        while (p < eol && !is_blank(*p)) ++p;
        if (p > start) fields_.emplace_back(start, static_cast<size_t>(p - start));
      }
      if (!fields_.empty()) return true;
    }
    fields_.clear();
    return false;
  }

  size_t size() const { return fields_.size(); }
  std::string_view operator[](size_t i) const { return fields_[i]; }
  int line() const { return line_; }
  size_t remaining() const { return data_.size() - pos_; }
  const std::string& path() const { return path_; }
  SourceLine here() const { return {path_, line_}; }
  [[noreturn]] void fail(const std::string& msg) const { input_error(here(), msg); }
  // For an error found at the end of the file: it names the file's last line.
  [[noreturn]] void fail_at_end(const std::string& msg) const { input_error({path_, last_line_}, msg); }

 private:
  std::string path_;
  std::string data_;
  size_t pos_ = 0;
  int line_ = 0;
  int last_line_ = 0;
  std::vector<std::string_view> fields_;
};

// Built by appending: GCC 12 warns falsely (-Wrestrict, its bug 105329) on "'" + std::string(...).
std::string quoted(std::string_view s) {
  std::string q;
  q.reserve(s.size() + 2);
  q.append(1, '\'').append(s).append(1, '\'');
  return q;
}

// "vertex 7: " when the item is known, "" for header fields.
std::string prefix(const char* item, std::string_view number) {
  if (!item) return "";
  return std::string(item) + " " + std::string(number) + ": ";
}

long long parse_int(const Lines& in, size_t i, const char* what, const char* item = nullptr,
                    std::string_view number = {}) {
  std::string_view s = in[i];
  const std::string_view all = s;
  if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);  // from_chars takes no '+', C does
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range) in.fail(prefix(item, number) + what + " " + quoted(all) + " is out of range");
  if (ec != std::errc() || ptr != s.data() + s.size())
    in.fail(prefix(item, number) + what + " " + quoted(all) + " is not an integer");
  return v;
}

double parse_double(const Lines& in, size_t i, const char* what, const char* item, std::string_view number) {
  std::string_view s = in[i];
  const std::string_view all = s;
  bool negative = false;
  if (s.size() > 1 && (s[0] == '+' || s[0] == '-')) {
    negative = s[0] == '-';
    s.remove_prefix(1);
  }
  // C's strtod also reads hexadecimal floats ("0x1.8p3"); from_chars wants them without the prefix.
  std::chars_format fmt = std::chars_format::general;
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    fmt = std::chars_format::hex;
    s.remove_prefix(2);
  }
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v, fmt);
  if (ec == std::errc::result_out_of_range && ptr == s.data() + s.size()) {
    // from_chars reports underflow the same way; a denormal-small value is a legal coordinate, so only a value
    // too large to hold is refused.
    const double back = std::strtod(std::string(all).c_str(), nullptr);
    if (std::isinf(back)) in.fail(prefix(item, number) + what + " " + quoted(all) + " is out of range");
    return back;
  }
  if (ec != std::errc() || ptr != s.data() + s.size() || (s.size() > 0 && (s[0] == '-' || s[0] == '+')))
    in.fail(prefix(item, number) + what + " " + quoted(all) + " is not a number");
  if (!std::isfinite(v)) in.fail(prefix(item, number) + what + " " + quoted(all) + " is not finite");
  return negative ? -v : v;
}

// Markers are integers in Triangle (read with strtol); a fractional one is almost surely a shifted column.
long long parse_marker(const Lines& in, size_t i, const char* item, std::string_view number) {
  const long long m = parse_int(in, i, "boundary marker", item, number);
  if (m < std::numeric_limits<int>::min() || m > std::numeric_limits<int>::max())
    in.fail(prefix(item, number) + "boundary marker " + std::to_string(m) + " is out of range");
  return m;
}

// A count from a header line. Each item needs a line of its own (a character and a newline at least), so a count
// above half the bytes left is impossible whatever is wrong further on; a count that is merely too large for the
// data gets the more precise "file ends after ..." or "missing fields" message when the reading gets there.
long long parse_count(const Lines& in, size_t i, const char* what) {
  const long long n = parse_int(in, i, what);
  if (n < 0) in.fail(std::string(what) + " " + std::to_string(n) + " is negative");
  const unsigned long long room = std::min<unsigned long long>((in.remaining() + 1) / 2, 0xFFFFFFFEull);
  if (static_cast<unsigned long long>(n) > room)
    in.fail(std::string(what) + " " + std::to_string(n) + " is impossible: the rest of the file (" +
            std::to_string(in.remaining()) + " bytes) cannot hold that many lines");
  return n;
}

// How many items of `fields` fields to reserve room for: never more than the rest of the file can hold, so a
// corrupt count cannot make the reader take gigabytes before the data runs out.
size_t reservable(const Lines& in, long long n, size_t fields) {
  return static_cast<size_t>(std::min<unsigned long long>(static_cast<unsigned long long>(n),
                                                          (in.remaining() + 1) / (2 * fields)));
}

void expect_fields(const Lines& in, size_t lo, size_t hi, const char* line_kind, const char* layout) {
  if (in.size() >= lo && in.size() <= hi) return;
  std::string expected = lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi);
  std::string msg = std::string(line_kind) + " has " + std::to_string(in.size()) + " field" +
                    (in.size() == 1 ? "" : "s") + ", expected " + expected + " (" + layout + ")";
  if (in.size() < lo) msg = "missing fields: " + msg;
  else msg = "too many fields: " + msg;
  in.fail(msg);
}

// Moves to the next significant line, or fails naming the end of the file.
void need_line(Lines& in, const std::string& what_is_missing) {
  if (!in.next()) in.fail_at_end("file ends before " + what_is_missing);
}

// "expected 12 vertices (declared on line 2), file ends after 7"
void need_item(Lines& in, long long count, const char* items, int header_line, long long got) {
  if (!in.next())
    in.fail_at_end("expected " + std::to_string(count) + " " + items + " (declared on line " +
                   std::to_string(header_line) + "), file ends after " + std::to_string(got));
}

struct NodeHeader {
  long long count = 0;
  int attrs = 0;
  int markers = 0;
  int line = 0;
};

// "<#vertices> <dimension> <#attributes> <#boundary markers>", Triangle's defaults for omitted trailing fields.
NodeHeader read_node_header(const Lines& in) {
  expect_fields(in, 1, 4, "the vertex count line", "#vertices, dimension, #attributes, #boundary markers");
  NodeHeader h;
  h.line = in.line();
  if (in.size() > 1) {
    const long long dim = parse_int(in, 1, "dimension");
    if (dim != 2) in.fail("dimension is " + std::to_string(dim) + ": only 2-dimensional input is supported");
  }
  if (in.size() > 2) {
    const long long a = parse_int(in, 2, "attribute count");
    if (a < 0) in.fail("attribute count " + std::to_string(a) + " is negative");
    if (static_cast<unsigned long long>(a) > in.remaining() / 2)
      in.fail("attribute count " + std::to_string(a) + " is impossible: the rest of the file (" +
              std::to_string(in.remaining()) + " bytes) cannot hold one vertex line with that many fields");
    h.attrs = static_cast<int>(a);
  }
  if (in.size() > 3) {
    const long long m = parse_int(in, 3, "boundary marker count");
    if (m != 0 && m != 1) in.fail("boundary marker count is " + std::to_string(m) + ": it must be 0 or 1");
    h.markers = static_cast<int>(m);
  }
  h.count = parse_count(in, 0, "vertex count");
  return h;
}

// The vertex lines after a node header; `in` stands on the header line.
void read_vertices(Lines& in, const NodeHeader& h, Pslg& p) {
  const size_t fields = 3 + static_cast<size_t>(h.attrs) + static_cast<size_t>(h.markers);
  const std::string layout = "number, x, y" +
                             (h.attrs ? ", " + std::to_string(h.attrs) + " attribute" + (h.attrs > 1 ? "s" : "") : "") +
                             (h.markers ? ", boundary marker" : "") + " as the header on line " +
                             std::to_string(h.line) + " declares";
  const size_t n = static_cast<size_t>(h.count);
  const size_t room = reservable(in, h.count, fields);
  p.points.reserve(room);
  p.point_markers.reserve(room);
  p.point_lines.reserve(room);
  p.num_point_attrs = h.attrs;
  if (h.attrs > 0) p.point_attrs.reserve(room);
  long long first = 1;
  for (size_t i = 0; i < n; ++i) {
    need_item(in, h.count, "vertices", h.line, static_cast<long long>(i));
    expect_fields(in, fields, fields, "vertex line", layout.c_str());
    const long long num = parse_int(in, 0, "vertex number");
    // Triangle takes the numbering from the first vertex; later ones must follow it so that segment endpoint
    // numbers mean what the author meant.
    if (i == 0) {
      if (num != 0 && num != 1)
        in.fail("first vertex is numbered " + std::to_string(num) + ": numbering must start at 0 or 1");
      first = num;
    } else if (num != first + static_cast<long long>(i)) {
      in.fail("vertex numbered " + std::to_string(num) + ", expected " + std::to_string(first + static_cast<long long>(i)) +
              ": vertices must be numbered consecutively");
    }
    const std::string_view label = in[0];
    p.points.push_back({parse_double(in, 1, "x coordinate", "vertex", label),
                        parse_double(in, 2, "y coordinate", "vertex", label)});
    if (h.attrs > 0) {
      auto& a = p.point_attrs.emplace_back(static_cast<size_t>(h.attrs));
      for (size_t k = 0; k < a.size(); ++k) a[k] = parse_double(in, 3 + k, "attribute", "vertex", label);
    }
    p.point_markers.push_back(h.markers ? static_cast<int>(parse_marker(in, fields - 1, "vertex", label)) : 0);
    p.point_lines.push_back(in.here());
  }
  p.first_index = static_cast<int>(first);
}

void expect_end(Lines& in, const char* last_section) {
  if (in.next())
    in.fail(std::string("unexpected line after the last section (") + last_section +
            "): is a count in a header too small?");
}

// A whole .node file into p (vertices, markers, attributes, first_index).
void read_node_file(Lines& in, Pslg& p) {
  if (!in.next()) in.fail_at_end("no data in the file: expected the vertex count line");
  const NodeHeader h = read_node_header(in);
  read_vertices(in, h, p);
  expect_end(in, "the vertex list");
}

}  // namespace

std::string node_path_beside(const std::string& poly_path) {
  if (ends_with(poly_path, ".poly")) return poly_path.substr(0, poly_path.size() - 5) + ".node";
  const size_t slash = poly_path.find_last_of('/');
  const size_t dot = poly_path.find_last_of('.');
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) return poly_path.substr(0, dot) + ".node";
  return poly_path + ".node";
}

Pslg read_node(const std::string& path) {
  Lines in(path, slurp(path));
  Pslg p;
  p.source = path;
  p.has_segments_section = false;
  read_node_file(in, p);
  return p;
}

Pslg read_pslg(const std::string& path) {
  if (ends_with(path, ".node")) return read_node(path);
  Lines in(path, slurp(path));
  Pslg p;
  p.source = path;
  p.has_segments_section = true;

  // Vertices: here, or (count 0) in the .node beside this file.
  if (!in.next()) in.fail_at_end("no data in the file: expected the vertex count line");
  const NodeHeader h = read_node_header(in);
  if (h.count > 0) {
    read_vertices(in, h, p);
  } else {
    const std::string node = node_path_beside(path);
    std::string data;
    try {
      data = slurp(node);
    } catch (const InputError& e) {
      in.fail("the vertex count is 0, so the vertices come from " + node + ", but " + e.what());
    }
    Lines nodes(node, std::move(data));
    read_node_file(nodes, p);
  }
  const long long nv = static_cast<long long>(p.points.size());
  const long long lo = p.first_index, hi = p.first_index + nv - 1;

  // Segments: "<#segments> <#boundary markers>", then "<segment#> <endpoint> <endpoint> [marker]".
  need_line(in, "the segment count line");
  expect_fields(in, 1, 2, "the segment count line", "#segments, #boundary markers");
  int seg_markers = 0;
  if (in.size() > 1) {
    const long long m = parse_int(in, 1, "boundary marker count");
    if (m != 0 && m != 1) in.fail("boundary marker count is " + std::to_string(m) + ": it must be 0 or 1");
    seg_markers = static_cast<int>(m);
  }
  const size_t seg_fields = 3 + static_cast<size_t>(seg_markers);
  const long long ns = parse_count(in, 0, "segment count");
  const int seg_header = in.line();
  const char* seg_layout = seg_markers ? "number, endpoint, endpoint, boundary marker" : "number, endpoint, endpoint";
  p.segments.reserve(reservable(in, ns, seg_fields));
  p.segment_lines.reserve(reservable(in, ns, seg_fields));
  for (size_t i = 0; i < static_cast<size_t>(ns); ++i) {
    need_item(in, ns, "segments", seg_header, static_cast<long long>(i));
    expect_fields(in, seg_fields, seg_fields, "segment line", seg_layout);
    parse_int(in, 0, "segment number");
    const std::string_view label = in[0];
    Segment& s = p.segments.emplace_back();
    for (int e = 0; e < 2; ++e) {
      const long long v = parse_int(in, 1 + static_cast<size_t>(e), "endpoint", "segment", label);
      if (v < lo || v > hi)
        in.fail("segment " + std::string(label) + ": endpoint " + std::to_string(v) + " is out of range (" +
                (nv ? "vertices are numbered " + std::to_string(lo) + ".." + std::to_string(hi) : "there are no vertices") +
                ")");
      (e ? s.b : s.a) = static_cast<uint32_t>(v - p.first_index);
    }
    if (seg_markers) s.marker = static_cast<int>(parse_marker(in, 3, "segment", label));
    p.segment_lines.push_back(in.here());
  }

  // Holes: "<#holes>", then "<hole#> <x> <y>".
  need_line(in, "the hole count line");
  expect_fields(in, 1, 1, "the hole count line", "#holes");
  const long long nh = parse_count(in, 0, "hole count");
  const int hole_header = in.line();
  p.holes.reserve(reservable(in, nh, 3));
  p.hole_lines.reserve(reservable(in, nh, 3));
  for (size_t i = 0; i < static_cast<size_t>(nh); ++i) {
    need_item(in, nh, "holes", hole_header, static_cast<long long>(i));
    expect_fields(in, 3, 3, "hole line", "number, x, y");
    parse_int(in, 0, "hole number");
    const std::string_view label = in[0];
    p.holes.push_back({{parse_double(in, 1, "x coordinate", "hole", label),
                        parse_double(in, 2, "y coordinate", "hole", label)}});
    p.hole_lines.push_back(in.here());
  }

  // Regions (optional): "<#regions>", then "<region#> <x> <y> <attribute> [max area]".
  if (!in.next()) return p;
  expect_fields(in, 1, 1, "the region count line", "#regional attributes and/or area constraints");
  const long long nr = parse_count(in, 0, "region count");
  const int region_header = in.line();
  p.regions.reserve(reservable(in, nr, 4));
  p.region_lines.reserve(reservable(in, nr, 4));
  for (size_t i = 0; i < static_cast<size_t>(nr); ++i) {
    need_item(in, nr, "regions", region_header, static_cast<long long>(i));
    expect_fields(in, 4, 5, "region line", "number, x, y, attribute, optional maximum area");
    parse_int(in, 0, "region number");
    const std::string_view label = in[0];
    Region& r = p.regions.emplace_back();
    r.p = {parse_double(in, 1, "x coordinate", "region", label), parse_double(in, 2, "y coordinate", "region", label)};
    r.attribute = parse_double(in, 3, "attribute", "region", label);
    r.max_area = in.size() > 4 ? parse_double(in, 4, "maximum area", "region", label) : -1.0;
    p.region_lines.push_back(in.here());
  }
  expect_end(in, "the region list");
  return p;
}

}  // namespace gdmr
