#include "api/cli_options.h"

#include "api/triangle_switches.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace gdmr {

#ifndef GDMR_VERSION
#define GDMR_VERSION "0.1.0"  // keep in step with project(VERSION) in the top-level CMakeLists.txt
#endif

namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

double number(const std::string& s, const std::string& what) {
  try {
    return to_double(s, what);
  } catch (const OptionError& e) {
    throw UsageError(e.what());
  }
}

int64_t count(const std::string& s, const std::string& what) {
  try {
    return to_count(s, what);
  } catch (const OptionError& e) {
    throw UsageError(e.what());
  }
}

namespace {

// The letters are parsed by the API (api/triangle_switches.h, shared with Python's gdmr.triangulate) straight
// into the CLI's own TriangleSwitches part.
void parse_switches(const std::string& word, CliOptions& o) {
  try {
    parse_triangle_switches(word.substr(1), word, o);
  } catch (const OptionError& e) {
    throw UsageError(e.what());
  }
}

// -I names the output like the input: it must not overwrite a file gdmr reads (Triangle would, losing the
// input), so any output that is an existing input file is refused before anything is read.
void refuse_overwriting_input(const std::string& base, const CliOptions& o) {
  std::vector<std::string> inputs = {o.input};
  if (o.refine_mesh)
    for (const char* suffix : {".node", ".ele", ".poly", ".area"}) inputs.push_back(o.mesh_base + suffix);
  else if (ends_with(o.input, ".poly"))
    inputs.push_back(base + ".node");  // a .poly listing no vertices reads them from the .node beside it
  std::vector<std::string> outputs;
  if (!o.no_node) outputs.push_back(base + ".node");
  if (!o.no_ele) outputs.push_back(base + ".ele");
  if ((o.pslg || o.convex_hull) && !o.no_poly) outputs.push_back(base + ".poly");
  for (const std::string& out : outputs)
    for (const std::string& in : inputs)
      if (out == in && std::filesystem::exists(in))
        throw UsageError("-I: the output " + out + " would overwrite an input file; leave it out (-N, -E, -P) or "
                         "name the output with --output BASE");
}

// Triangle's input naming: a .node or .poly suffix is stripped (a .poly also switches -p on); a name without
// either suffix reads name.poly with -p and name.node without.
void resolve_names(const std::string& arg, const std::string& output, CliOptions& o) {
  std::string base;
  if (o.refine_mesh) {
    // -r reads a mesh: base.node + base.ele (+ .poly with -p, + .area with -a), whichever of them is named.
    base = arg;
    for (const char* suffix : {".node", ".ele", ".poly", ".area"})
      if (ends_with(arg, suffix)) base = arg.substr(0, arg.size() - std::char_traits<char>::length(suffix));
    o.mesh_base = base;
    o.input = base + ".ele";
    if (ends_with(arg, ".poly")) o.pslg = true;  // as without -r, naming the .poly means -p
  } else if (ends_with(arg, ".node")) {
    base = arg.substr(0, arg.size() - 5);
    o.input = arg;
    o.input_is_node = true;
  } else if (ends_with(arg, ".poly")) {
    base = arg.substr(0, arg.size() - 5);
    o.input = arg;
    o.pslg = true;
  } else if (ends_with(arg, ".ele") || ends_with(arg, ".area")) {
    throw UsageError(arg + ": a mesh file; refining an existing mesh needs -r (gdmr -rq30 name.1)");
  } else {
    base = arg;
    o.input = arg + (o.pslg ? ".poly" : ".node");
    o.input_is_node = !o.pslg;
  }
  o.output_base = !output.empty() ? output : o.no_iteration_numbers ? base : next_iteration_name(base);
  if (o.no_iteration_numbers && output.empty()) refuse_overwriting_input(base, o);
}

}  // namespace

std::string next_iteration_name(const std::string& base) {
  const size_t slash = base.find_last_of('/');
  const size_t name_start = slash == std::string::npos ? 0 : slash + 1;
  const size_t dot = base.find_last_of('.');
  // Only a dot inside the file name (not the first character, as Triangle) followed by digits only.
  if (dot != std::string::npos && dot > name_start && dot + 1 < base.size()) {
    const std::string tail = base.substr(dot + 1);
    bool digits = tail.size() <= 9;
    for (char c : tail) digits = digits && is_digit(c);
    if (digits) return base.substr(0, dot + 1) + std::to_string(std::stol(tail) + 1);
  }
  return base + ".1";
}

CliOptions parse_command_line(const std::vector<std::string>& args) {
  CliOptions o;
  std::vector<std::string> inputs;
  std::string output;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) == 0 && a.size() > 2) {
      std::string name = a.substr(2), value;
      bool has_value = false;
      if (const size_t eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        has_value = true;
      }
      auto needs_value = [&]() -> std::string {
        if (has_value) return value;
        if (i + 1 >= args.size()) throw UsageError("--" + name + " needs a value");
        return args[++i];
      };
      auto no_value = [&]() {
        if (has_value) throw UsageError("--" + name + " takes no value");
      };
      if (name == "backend") {
        o.backend = needs_value();
      } else if (name == "device") {
        o.device = static_cast<int>(count(needs_value(), "--device"));
      } else if (name == "gpu-memory") {
        o.gpu_memory_mib = count(needs_value(), "--gpu-memory");
        if (o.gpu_memory_mib == 0) throw UsageError("--gpu-memory 0: the budget must be at least 1 MiB");
      } else if (name == "profile") {
        no_value();
        o.profile = true;
      } else if (name == "list-devices") {
        no_value();
        o.list_devices = true;
      } else if (name == "output") {
        output = needs_value();
        if (output.empty()) throw UsageError("--output needs a non-empty base name");
      } else if (name == "vtu") {
        o.vtu = needs_value();
      } else if (name == "msh") {
        o.msh = needs_value();
      } else if (name == "msh22") {
        o.msh22 = needs_value();
      } else if (name == "svg") {
        o.svg = needs_value();
      } else if (name == "png") {
        o.png = needs_value();
      } else if (name == "stats") {
        o.stats = needs_value();
      } else if (name == "check") {
        no_value();
        o.check = true;
      } else if (name == "mis") {
        const std::string v = needs_value();
        if (v != "host" && v != "device") throw UsageError("--mis " + v + ": host or device");
        o.device_mis = v == "device";
      } else if (name == "loop") {
        const std::string v = needs_value();
        if (v != "resident" && v != "passes") throw UsageError("--loop " + v + ": resident or passes");
        o.resident = v == "resident";
      } else if (name == "batch") {
        const std::string v = needs_value();
        const int64_t b = count(v, "--batch");
        if (b < 1 || b > 64) throw UsageError("--batch " + v + ": iterations per submit, 1 to 64");
        o.resident_batch = static_cast<uint32_t>(b);
      } else if (name == "no-shells") {
        no_value();
        o.concentric_shells = false;
      } else if (name == "circumcentres" || name == "circumcenters") {
        no_value();
        o.off_centres = false;
      } else if (name == "no-star-search") {
        no_value();
        o.star_search = false;
      } else if (name == "coarsen" || name == "no-coarsen") {
        no_value();
        o.coarsen = name == "coarsen" ? RefineOptions::Coarsen::kOn : RefineOptions::Coarsen::kOff;
      } else if (name == "worst-first") {
        no_value();
        o.graded_order = false;
      } else if (name == "diametral-circles") {
        no_value();
        o.diametral_lenses = false;
      } else if (name == "mean-quality") {
        const std::string v = needs_value();
        o.mean_quality = number(v, "--mean-quality");
        if (!(o.mean_quality > 0 && o.mean_quality <= 1))
          throw UsageError("--mean-quality " + v + ": the mean quality lies in (0, 1]");
      } else if (name == "max-iterations") {
        o.max_iterations = count(needs_value(), "--max-iterations");
      } else if (name == "strict-segments") {
        no_value();
        o.strict_segments = true;
      } else if (name == "partial") {
        no_value();
        o.partial = true;
      } else if (name == "size-points") {
        o.size_points = needs_value();
      } else if (name == "size-mesh") {
        o.size_mesh = needs_value();
      } else if (name == "size-boundary" || name == "size-max" || name == "gradation") {
        const std::string v = needs_value();
        const double x = number(v, "--" + name);
        if (!(x > 0)) throw UsageError("--" + name + " " + v + ": must be positive");
        (name == "size-boundary" ? o.size_boundary : name == "size-max" ? o.size_max : o.gradation) = x;
      } else if (name == "size-grid") {
        o.size_grid = count(needs_value(), "--size-grid");
        if (o.size_grid < 2 || o.size_grid > 8192) throw UsageError("--size-grid: between 2 and 8192 nodes");
      } else if (name == "help") {
        no_value();
        o.help = true;
      } else if (name == "version") {
        no_value();
        o.version = true;
      } else {
        throw UsageError("unknown option " + a + " (gdmr --help lists the options)");
      }
    } else if (a.size() > 1 && a[0] == '-') {
      parse_switches(a, o);
    } else if (a == "-" || a.empty()) {
      throw UsageError("'" + a + "' is not an input file name (gdmr reads .poly and .node files, not stdin)");
    } else {
      inputs.push_back(a);
    }
  }
  if (o.help || o.version || o.list_devices) return o;
  if (inputs.empty()) throw UsageError("no input file given (gdmr -h shows how to call it)");
  if (inputs.size() > 1) throw UsageError("more than one input file given: '" + inputs[0] + "' and '" + inputs[1] + "'");
  resolve_names(inputs[0], output, o);
  if (o.refine_mesh && o.convex_hull)
    o.notes.push_back("-c has no effect with -r: the mesh's own boundary is kept");
  if (o.conforming && o.no_boundary_steiner > 0)
    o.notes.push_back("-D with -Y: segments that may not be split can stay encroached, so the mesh need not be "
                      "conforming Delaunay there");
  return o;
}

std::string version_text() { return std::string("gdmr ") + GDMR_VERSION + "\n"; }

std::string usage_text() {
  return R"(gdmr: Delaunay refinement (Ruppert) as data-parallel passes, with Triangle's command line.

usage: gdmr [-switches] [--options] input.poly | input.node
       gdmr -r[switches] [--options] mesh.1      (refine mesh.1.node + mesh.1.ele, writes mesh.2.*)

Triangle switches (may be concatenated, numbers follow their letter: -pq30a0.08):
  -p         triangulate a PSLG (implied by a .poly input); with -r: read the mesh's .poly (its segments)
  -r         refine an existing mesh: name.node + name.ele (-p: + name.poly, -a: + name.area)
  -q[deg]    quality mesh: no angle below deg (default 20.7)
  -a[area]   no triangle larger than area; -a alone: the .poly's regional area bounds (-r: the .area file)
  -A         regional attributes: one attribute per triangle in the .ele
  -O         ignore the holes of the .poly
  -c         keep the convex hull (concavities are meshed)
  -D         conforming Delaunay: every triangle is Delaunay, not only constrained Delaunay
  -Y / -YY   no Steiner points on boundary segments / on any segment
  -S[n]      at most n Steiner points (-S alone: none)
  -z         number output from zero
  -I         no iteration number in the output names (name.poly -> name.node, name.ele; never over an input)
  -j         leave vertices no triangle uses out of the .node
  -B         no boundary markers in .node, .poly, .edge
  -o2        six-node (second-order) triangles in .ele, --msh and --vtu
  -X         accepted (gdmr's arithmetic is always exact)
  -e / -n    also write .edge / .neigh
  -N -E -P   do not write .node / .ele / .poly
  -C         check the result (as --check)
  -Q / -V    quiet / verbose (quality statistics, phase timings; -VV every iteration)
  -h         this help
Long options:
  --backend cpu|vulkan|cuda|auto   refinement backend (default auto: CUDA on an NVIDIA device, else a hardware
                      GPU through Vulkan, else the serial CPU reference)
  --device N          GPU to use (Vulkan: index from --list-devices, or env GDMR_VK_DEVICE; CUDA: ordinal)
  --list-devices      list the Vulkan devices and exit
  --profile           print GPU time per pass (Vulkan)
  --gpu-memory MIB    stop with a clear message when the GPU backend would hold more than MIB MiB (Vulkan)
  --output BASE       write BASE.node, BASE.ele, ... (default: input name with its iteration number + 1)
  --vtu FILE          also write a VTK .vtu file
  --msh FILE          also write a gmsh MSH 4.1 file (boundary lines and physical groups for BCs)
  --msh22 FILE        also write a gmsh MSH 2.2 file (the same content, the older format)
  --svg FILE          also write an SVG picture (triangles coloured by smallest angle)
  --png FILE          also write a PNG picture
  --stats FILE.json   counts, quality, timings and the per-iteration trace as JSON
  --check             check the mesh (Delaunay, conformity, requested bounds); exit 3 if it fails
  --no-shells         split segments at midpoints only (no concentric shells at small input angles)
  --circumcentres     insert plain circumcentres of poor triangles (the seed paper's rule) instead of off-centres
  --no-star-search    above -q34, keep the off-centre instead of searching for the point that leaves the fewest
                      poor triangles around it
  --no-coarsen        keep every Steiner point refinement inserted (default with -q alone: once the bounds hold,
                      remove the points they do not need: up to half the triangles, a fifth at the median)
  --coarsen           coarsen also with area bounds or a sizing field (serial on the host: slower on large meshes)
  --diametral-circles a subsegment is encroached inside its diametral circle (default with -q: its diametral lens)
  --worst-first       with -q and no area bound, take the worst triangles first (default there: the shortest
                      edge first, the iteration's points kept two triangles apart, as Triangle's order grades)
  --mis host|device   independent sets: greedy on the host (the paper's, default) or claim passes on the device
  --loop resident|passes  with --mis device on a GPU backend: whole iterations recorded on the GPU, the host
                      reading one small state block per batch (resident, default), or the host driving each pass
  --batch N           resident loop: iterations per submit (1..64, default 8)
  --mean-quality Q    stop once the mean triangle quality reaches Q (implies -q)
  --size-points F     sizing field: point sizes from F.node (first vertex attribute = edge length there)
  --size-mesh BASE    sizing field: background mesh BASE.node (attribute = size) + BASE.ele, linear on triangles
  --size-boundary H   sizing field: edge length H along the input segments
  --size-max H        sizing field: no edge longer than about H anywhere (alone: a uniform size)
  --gradation G       sizes grow by at most G per unit length away from small ones (default 0.3)
  --size-grid N       sizing grid resolution, nodes along the longer side (default 512)
  --strict-segments   refuse crossing segments and segments outside the domain (default: split / drop them,
                      with a warning, as Triangle does)
  --max-iterations N  stop after N refinement iterations
  --partial           when -S, --max-iterations or --gpu-memory stops refinement before the bounds hold, write
                      the mesh so far anyway (marked as not meeting them); without it none is written, exit 6
  --help, --version
Exit status: 0 done, 1 bad input file, 2 bad command line, 3 --check failed, 4 internal error,
6 stopped before meeting the bounds (no mesh written without --partial).
Details: docs/CLI.md
)";
}

CliOptions parse_triangle_switches(const std::string& switches) {
  CliOptions o;
  if (!switches.empty()) parse_switches(switches[0] == '-' ? switches : "-" + switches, o);
  return o;
}

}  // namespace gdmr
