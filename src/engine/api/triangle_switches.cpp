#include "api/triangle_switches.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace gdmr {

namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// The number glued to a switch letter at w[i]: Triangle takes the digits and dots that follow. For -a an exponent
// is accepted too (areas in square kilometres vs. millimetres need one), which Triangle does not do; an 'e' only
// counts as an exponent when a digit (or a sign and a digit) follows, so "pa0.5e" still asks for an .edge file.
// Leaves i on the last character consumed.
std::string take_number(const std::string& w, size_t& i, bool allow_exponent) {
  size_t j = i + 1;
  std::string s;
  while (j < w.size() && (is_digit(w[j]) || w[j] == '.')) s += w[j++];
  if (allow_exponent && !s.empty() && j < w.size() && (w[j] == 'e' || w[j] == 'E')) {
    size_t k = j + 1;
    if (k < w.size() && (w[k] == '+' || w[k] == '-')) ++k;
    if (k < w.size() && is_digit(w[k])) {
      s.append(w, j, k - j);
      j = k;
      while (j < w.size() && is_digit(w[j])) s += w[j++];
    }
  }
  i = j - 1;
  return s;
}


// Triangle switches gdmr knows but does not implement: refusing them with the reason beats silently producing a
// different mesh than the user expects. Each text is the whole message.
const char* unsupported_reason(char c) {
  switch (c) {
    case 'u': return "-u (a triangle test compiled into Triangle) is not supported; use -a or a sizing field "
                     "(--size-points, --size-mesh)";
    case 'v': return "-v (Voronoi diagram output) is not supported";
    case 'g': return "-g (OFF files for Geomview) is not supported; --vtu or --msh writes the mesh for viewers";
    case 's': return "-s (segments recovered by splitting instead of constrained Delaunay) is not supported; -D "
                     "gives a conforming Delaunay mesh";
    case 'L': return "-L is not supported";
    case 'w':
    case 'W': return "-w and -W (weighted Delaunay triangulations) are not supported";
    default: return nullptr;
  }
}

}  // namespace

// Strict conversions: Triangle's strtod would read "30.5.5" as 30.5; a typo like that should not pass silently.
double to_double(const std::string& s, const std::string& what) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v))
    throw OptionError(what + ": '" + s + "' is not a number");
  return v;
}

int64_t to_count(const std::string& s, const std::string& what) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || v < 0)
    throw OptionError(what + ": '" + s + "' is not a non-negative whole number");
  return static_cast<int64_t>(v);
}

void parse_triangle_switches(const std::string& w, const std::string& word, TriangleSwitches& o) {
  int y_count = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    const char c = w[i];
    switch (c) {
      case 'p': o.pslg = true; break;
      case 'r': o.refine_mesh = true; break;
      case 'q': {
        o.quality = true;
        const std::string n = take_number(w, i, false);
        if (!n.empty()) {
          o.min_angle_deg = to_double(n, "-q (minimum angle in degrees)");
          if (o.min_angle_deg < 0 || o.min_angle_deg >= 60)
            throw OptionError("-q" + n + ": the minimum angle must be at least 0 and below 60 degrees");
          if (o.min_angle_deg > 37)
            o.notes.push_back("-q" + n + ": minimum angles above about 37 degrees may keep refinement from ending; "
                              "-S or --max-iterations puts a limit on it");
        }
        break;
      }
      case 'a': {
        const std::string n = take_number(w, i, true);
        if (n.empty()) {
          o.regional_areas = true;
        } else {
          o.max_area = to_double(n, "-a (maximum triangle area)");
          if (!(o.max_area > 0)) throw OptionError("-a" + n + ": the maximum area must be greater than zero");
        }
        break;
      }
      case 'A': o.region_attributes = true; break;
      case 'c': o.convex_hull = true; break;
      case 'D': o.conforming = true; break;
      case 'Y': ++y_count; break;
      case 'S': {
        const std::string n = take_number(w, i, false);
        o.max_steiner = n.empty() ? 0 : to_count(n, "-S (maximum number of Steiner points)");
        break;
      }
      case 'Q': o.quiet = true; break;
      case 'V': ++o.verbose; break;
      case 'N': o.no_node = true; break;
      case 'E': o.no_ele = true; break;
      case 'P': o.no_poly = true; break;
      case 'z': o.zero_based = true; break;
      case 'e': o.edges = true; break;
      case 'n': o.neighbours = true; break;
      case 'C': o.check = true; break;
      case 'B': o.no_boundary_markers = true; break;
      case 'j': o.jettison = true; break;
      case 'I': o.no_iteration_numbers = true; break;
      case 'O': o.ignore_holes = true; break;
      case 'X':
        // Triangle's -X turns its exact arithmetic off for speed; gdmr's predicates are exact and filtered, so
        // there is nothing to turn off and nothing to gain. Accepted silently: scripts pass it routinely.
        break;
      case 'o':
        if (i + 1 < w.size() && w[i + 1] == '2') {
          ++i;
          o.second_order = true;
          break;
        }
        throw OptionError("switch -o in '" + word + "': Triangle's -o takes 2 (-o2, six-node triangles)");
      case 'h':
      case 'H':
      case '?': o.help = true; break;
      case 'i':
      case 'F':
      case 'l':
        // Triangle's choice of Delaunay algorithm; the result is the same triangulation whichever is used.
        o.notes.push_back(std::string("-") + c + " (Triangle's choice of triangulation algorithm) is ignored");
        break;
      default:
        if (const char* why = unsupported_reason(c)) throw OptionError(std::string(why) + " (in '" + word + "')");
        throw OptionError(std::string("unknown switch -") + c + " in '" + word + "' (gdmr -h lists the switches)");
    }
  }
  if (y_count > 0) o.no_boundary_steiner = std::max(o.no_boundary_steiner, std::min(y_count, 2));
}

MeshOptions mesh_options(const TriangleSwitches& s) {
  MeshOptions m;
  if (s.quality) m.min_angle_deg = s.min_angle_deg;
  m.max_area = s.max_area;
  m.regional_areas = s.regional_areas;
  m.conforming = s.conforming;
  m.convex_hull = s.convex_hull;
  m.no_steiner_on_segments = s.no_boundary_steiner;
  m.max_steiner = s.max_steiner;
  return m;
}

}  // namespace gdmr
