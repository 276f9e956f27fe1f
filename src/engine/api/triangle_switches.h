// Triangle's switch letters ("pq30a0.08eB"), parsed once for the gdmr program (src/cli/cli_options.cpp) and
// gdmr.triangulate(dict, "pq30a0.1") in Python. docs/CLI.md describes every letter; the fields say what each sets.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mesh_options.h"

namespace gdmr {

struct TriangleSwitches {
  bool pslg = false;                // -p (the CLI implies it for a .poly input, as Triangle does)
  bool refine_mesh = false;         // -r: refine an existing mesh (.node + .ele; -p: + .poly, -a: + .area)
  bool quality = false;             // -q
  double min_angle_deg = 20.7;      // -q<deg>
  double max_area = -1;             // -a<area>
  bool regional_areas = false;      // -a alone
  bool region_attributes = false;   // -A
  bool convex_hull = false;         // -c
  bool conforming = false;          // -D
  int no_boundary_steiner = 0;      // -Y = 1, -YY = 2
  int64_t max_steiner = -1;         // -S<n> (-S alone: 0)
  bool quiet = false;               // -Q
  int verbose = 0;                  // -V (count)
  bool no_node = false, no_ele = false, no_poly = false;  // -N -E -P
  bool zero_based = false;          // -z
  bool edges = false;               // -e
  bool neighbours = false;          // -n
  bool check = false;               // -C
  bool no_boundary_markers = false; // -B
  bool jettison = false;            // -j: unused vertices left out of the .node
  bool no_iteration_numbers = false;  // -I: output named like the input (name.poly -> name.node, ...)
  bool ignore_holes = false;        // -O
  bool second_order = false;        // -o2: six-node triangles
  bool help = false;                // -h -H -?
  // -X (exact arithmetic off in Triangle) and -i -F -l (its choice of algorithm) set nothing; the latter three
  // add a note. Notes are harmless oddities, printed as warnings.
  std::vector<std::string> notes;
};

// Adds the letters of one switch word (without its dash; `word` is the word as given, for messages) to `s`.
// Throws OptionError with a one-line message for an unknown letter, a switch gdmr does not implement (-u -v -g -s
// -L -w -W: the message says what it is and what to use), or a bad number.
void parse_triangle_switches(const std::string& letters, const std::string& word, TriangleSwitches& s);

// Strict number conversions for switch values (Triangle's strtod would read "30.5.5" as 30.5): the whole string
// must be a finite number / a non-negative whole number, else OptionError "<what>: '<s>' is not ...".
double to_double(const std::string& s, const std::string& what);
int64_t to_count(const std::string& s, const std::string& what);

// The bounds and rules the switches ask for, as MeshOptions (backend and device left at their defaults).
MeshOptions mesh_options(const TriangleSwitches& s);

}  // namespace gdmr
