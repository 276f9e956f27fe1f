// The Python module `gdmr`: Ruppert refinement of planar domains, on the CPU or a GPU, from numpy arrays.
//
//   import gdmr
//   r = gdmr.refine(vertices, segments, holes=[[0.5, 0.5]], min_angle=30, max_area=0.01)
//   r.vertices (n, 2) float64, r.triangles (m, 3) uint32, r.neighbours, r.segments, r.segment_markers, ...
//   r.stats["iterations"], r.stats["quality"]["min_angle"], ...
//
// Every binding is a thin layer over the C++ API (src/engine/api): the same validation, the same errors with the
// same messages as the CLI (gdmr.InputError, a ValueError), the same meshes.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "api/gdmr.h"
#include "interrupt.h"
#include "numpy_arrays.h"
#include "stats_dicts.h"
#include "triangulate.h"

namespace py = pybind11;
using namespace gdmr;
using namespace gdmr::python;

namespace {

// What gdmr.refine hands back: the mesh's arrays, the run's statistics and (check=True) the checker's verdict.
struct Result {
  py::dict arrays;
  py::dict stats;
  py::object check = py::none();
};

Result make_result(Mesher& m, bool run_check) {
  Result r;
  MeshArrays a;
  MeshStats s;
  CheckReport c;
  {
    py::gil_scoped_release nogil;  // downloading and measuring a big mesh takes a while
    a = m.arrays();
    s = m.stats();
    if (run_check) c = m.check();
  }
  r.arrays = mesh_to_python(std::move(a));
  r.stats = stats_dict(s);
  if (run_check) r.check = check_dict(c);
  return r;
}

// Keyword options shared by gdmr.refine and gdmr.Mesher, onto MeshOptions. Unknown keywords and values of the
// wrong type raise TypeError, as for any Python function.
struct Keywords {
  MeshOptions opt;
  py::object segment_markers = py::none(), vertex_markers = py::none(), vertex_attributes = py::none();
  py::object progress = py::none();
  bool check = false;
};

template <class T>
T keyword(const char* fn, const std::string& key, const py::handle& value, const char* what) {
  try {
    return value.cast<T>();
  } catch (const py::cast_error&) {
    throw py::type_error(std::string(fn) + "(): " + key + " must be " + what + ", got " +
                         std::string(py::str(value.get_type().attr("__name__"))));
  }
}

Keywords parse_keywords(const char* fn, const py::kwargs& kw, bool run_keywords) {
  Keywords k;
  MeshOptions& o = k.opt;
  // A Triangle switch string first, so that the keywords refine it whatever order they come in.
  if (kw.contains("switches"))
    apply_switches(keyword<std::string>(fn, "switches", kw["switches"], "a string of Triangle switches"), o);
  for (const auto& [key_obj, value] : kw) {
    const std::string key = py::str(key_obj);
    const bool none = value.is_none();
    if (key == "switches") {
      // applied above
    } else if (key == "min_angle") {
      o.min_angle_deg = none ? -1 : keyword<double>(fn, key, value, "a number (degrees) or None");
      if (!none && !(o.min_angle_deg >= 0 && o.min_angle_deg < 60))
        throw OptionError("min_angle " + std::string(py::str(value)) +
                          ": the minimum angle must be at least 0 and below 60 degrees");
    } else if (key == "max_area") {
      o.max_area = none ? -1 : keyword<double>(fn, key, value, "a number or None");
      if (!none && !(o.max_area > 0))
        throw OptionError("max_area " + std::string(py::str(value)) + ": the maximum area must be greater than zero");
    } else if (key == "regional_areas") {
      o.regional_areas = keyword<bool>(fn, key, value, "True or False");
    } else if (key == "conforming") {
      o.conforming = keyword<bool>(fn, key, value, "True or False");
    } else if (key == "strict_segments") {
      o.strict_segments = keyword<bool>(fn, key, value, "True or False");
    } else if (key == "convex_hull") {
      o.convex_hull = keyword<bool>(fn, key, value, "True or False");
    } else if (key == "shells") {
      o.concentric_shells = keyword<bool>(fn, key, value, "True or False");
    } else if (key == "off_centres") {
      o.off_centres = keyword<bool>(fn, key, value, "True or False");
    } else if (key == "star_search") {
      o.star_search = keyword<bool>(fn, key, value, "True or False");
    } else if (key == "coarsen") {
      if (py::isinstance<py::str>(value) && value.cast<std::string>() == "auto")
        o.coarsen = RefineOptions::Coarsen::kAuto;
      else
        o.coarsen = keyword<bool>(fn, key, value, "True, False or 'auto'") ? RefineOptions::Coarsen::kOn
                                                                           : RefineOptions::Coarsen::kOff;
    } else if (key == "graded_order") {
      o.graded_order = keyword<bool>(fn, key, value, "True or False");
    } else if (key == "diametral_lenses") {
      o.diametral_lenses = keyword<bool>(fn, key, value, "True or False");
    } else if (key == "no_steiner_on_segments") {
      o.no_steiner_on_segments = keyword<int>(fn, key, value, "0, 1 or 2");
    } else if (key == "max_steiner") {
      o.max_steiner = none ? -1 : keyword<int64_t>(fn, key, value, "an integer or None");
    } else if (key == "max_iterations") {
      o.max_iterations = none ? -1 : keyword<int64_t>(fn, key, value, "an integer or None");
    } else if (key == "mean_quality") {
      o.mean_quality = none ? -1 : keyword<double>(fn, key, value, "a number in (0, 1] or None");
      if (!none && !(o.mean_quality > 0 && o.mean_quality <= 1))
        throw OptionError("mean_quality " + std::string(py::str(value)) + ": the mean quality lies in (0, 1]");
    } else if (key == "backend") {
      o.backend = keyword<std::string>(fn, key, value, "'auto', 'cpu', 'vulkan' or 'cuda'");
    } else if (key == "device") {
      o.device = none ? -1 : keyword<int>(fn, key, value, "an integer or None");
    } else if (key == "gpu_memory_mib") {
      o.gpu_memory_budget = none ? 0 : keyword<uint64_t>(fn, key, value, "a whole number of MiB or None") << 20;
    } else if (key == "segment_markers") {
      k.segment_markers = py::reinterpret_borrow<py::object>(value);
    } else if (key == "vertex_markers") {
      k.vertex_markers = py::reinterpret_borrow<py::object>(value);
    } else if (key == "vertex_attributes") {
      k.vertex_attributes = py::reinterpret_borrow<py::object>(value);
    } else if (run_keywords && key == "progress") {
      k.progress = py::reinterpret_borrow<py::object>(value);
    } else if (run_keywords && key == "check") {
      k.check = keyword<bool>(fn, key, value, "True or False");
    } else {
      throw py::type_error(std::string(fn) + "() got an unexpected keyword argument '" + key + "'");
    }
  }
  return k;
}

// The input: a gdmr.Input (from read_poly, keeping file:line for messages) or arrays.
Pslg input_of(const py::object& vertices, const py::object& segments, const py::object& holes,
              const py::object& regions, const Keywords& k) {
  if (py::isinstance<Pslg>(vertices)) {
    if (!segments.is_none() || !holes.is_none() || !regions.is_none() || !k.segment_markers.is_none() ||
        !k.vertex_markers.is_none() || !k.vertex_attributes.is_none())
      throw py::type_error("a gdmr.Input already holds segments, holes, regions and markers: pass none of them");
    return vertices.cast<const Pslg&>();
  }
  return pslg_from_python(vertices, segments, holes, regions, k.segment_markers, k.vertex_markers,
                          k.vertex_attributes);
}

Mesher make_mesher(Pslg input, const MeshOptions& opt) {
  py::gil_scoped_release nogil;
  return Mesher(std::move(input), opt);
}

// Mesher::run with a Python callable as the progress observer; the GIL is released while refining and taken
// back for each call, which also runs Python's signal handlers (interrupt.h).
void run(Mesher& m, const py::object& progress) {
  run_interruptible(m, [&progress](const IterationStats& it) {
    if (progress.is_none()) return true;
    const py::object answer = progress(iteration_dict(it));
    if (answer.is_none()) return true;
    const int truth = PyObject_IsTrue(answer.ptr());
    if (truth < 0) throw py::error_already_set();
    return truth == 1;
  });
}

py::object array_attr(const Result& r, const char* name) { return r.arrays[name]; }
py::object pslg_item(const Pslg& p, const char* name) { return pslg_to_python(p)[name]; }

std::string count(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

const char* kOptionsDoc = R"(
Options (keywords; all optional):
  switches=""            Triangle's switches as the gdmr CLI reads them, e.g. "pq30a0.1" (-q -a -D -c -Y -S; the
                         keywords below override them; file and message switches are ignored)
  min_angle=None         no angle below this many degrees (Triangle's -q; 20.7 is Ruppert's guarantee, < 60)
  max_area=None          no triangle larger than this (-a<area>)
  regional_areas=False   each region's own max_area bounds its triangles (-a)
  conforming=False       conforming Delaunay: every edge Delaunay (-D)
  convex_hull=False      mesh the convex hull, concavities included (-c)
  strict_segments=False  refuse crossing segments (default: split at the crossing, as Triangle does)
  shells=True            False: split segments at midpoints only (--no-shells)
  off_centres=True       False: plain circumcentres of poor triangles (--circumcentres)
  star_search=True       False: no star search above 34 degrees (--no-star-search)
  coarsen='auto'         True: remove the Steiner points the bounds do not need with any bounds (--coarsen);
                         False: keep them all (--no-coarsen); 'auto': with an angle bound alone
  diametral_lenses=True  False: encroachment by diametral circles (--diametral-circles)
  graded_order=True      False: worst triangles first even without an area bound (--worst-first)
  no_steiner_on_segments=0  1: no Steiner points on boundary segments (-Y); 2: on any segment (-YY)
  max_steiner=None       at most this many Steiner points (-S<n>)
  max_iterations=None    at most this many iterations (--max-iterations)
  mean_quality=None      stop once the mean triangle quality reaches this, in (0, 1] (--mean-quality)
  backend="auto"         "auto", "cpu", "vulkan" or "cuda" (--backend)
  device=None            GPU index (--device)
  gpu_memory_mib=None    device-memory budget of the Vulkan backend (--gpu-memory)
  segment_markers=None   (s,) int: a marker per input segment, carried to its subsegments
  vertex_markers=None    (n,) int: a marker per input vertex
  vertex_attributes=None (n, k) float: attributes per input vertex, interpolated linearly at Steiner points
Input arrays: vertices (n, 2); segments (s, 2) of 0-based vertex ids, or None for a point set (the convex hull
is meshed); holes (h, 2); regions (k, 4) of x, y, attribute, max_area, or (k, 3) without max_area.
Bad input raises gdmr.InputError (a ValueError) with the message the gdmr CLI prints; bad options and
unavailable backends raise gdmr.OptionError (a ValueError).)";

}  // namespace

PYBIND11_MODULE(gdmr, m) {
  m.doc() = "gdmr: quality triangle meshes of planar domains (Ruppert refinement as data-parallel passes, CPU or GPU)";
  m.attr("__version__") = GDMR_VERSION;

  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<OptionError>(m, "OptionError", PyExc_ValueError);
  py::register_exception<LimitError>(m, "LimitError", PyExc_RuntimeError);

  py::class_<Pslg>(m, "Input", "A planar straight-line graph: from read_poly (keeping file:line for errors) or arrays.")
      .def(py::init([](const py::object& vertices, const py::object& segments, const py::object& holes,
                       const py::object& regions, const py::object& segment_markers,
                       const py::object& vertex_markers) {
             return pslg_from_python(vertices, segments, holes, regions, segment_markers, vertex_markers);
           }),
           py::arg("vertices"), py::arg("segments") = py::none(), py::arg("holes") = py::none(),
           py::arg("regions") = py::none(), py::arg("segment_markers") = py::none(),
           py::arg("vertex_markers") = py::none())
      .def_property_readonly("vertices", [](const Pslg& p) { return pslg_item(p, "vertices"); })
      .def_property_readonly("segments", [](const Pslg& p) { return pslg_item(p, "segments"); })
      .def_property_readonly("segment_markers", [](const Pslg& p) { return pslg_item(p, "segment_markers"); })
      .def_property_readonly("vertex_markers", [](const Pslg& p) { return pslg_item(p, "vertex_markers"); })
      .def_property_readonly("holes", [](const Pslg& p) { return pslg_item(p, "holes"); })
      .def_property_readonly("regions", [](const Pslg& p) { return pslg_item(p, "regions"); })
      .def_readonly("source", &Pslg::source)
      .def("__repr__", [](const Pslg& p) {
        return "<gdmr.Input " + (p.source.empty() ? std::string("from arrays") : p.source) + ": " +
               count(p.points.size(), "vertex", "vertices") + ", " + count(p.segments.size(), "segment", "segments") +
               ", " + count(p.holes.size(), "hole", "holes") + ", " +
               count(p.regions.size(), "region", "regions") + ">";
      });

  m.def("read_poly", [](const std::string& path) { return read_input(path); }, py::arg("path"),
        "Reads a Triangle .poly (or .node) file into a gdmr.Input. Raises gdmr.InputError('file:line: problem').");

  py::class_<Result>(m, "Result", "A mesh: numpy arrays, 0-based, triangles counter-clockwise; stats is a dict.")
      .def_property_readonly("vertices", [](const Result& r) { return array_attr(r, "vertices"); },
                             "(n, 2) float64: input vertices first, in input order, then Steiner points")
      .def_property_readonly("triangles", [](const Result& r) { return array_attr(r, "triangles"); },
                             "(m, 3) uint32 vertex ids, counter-clockwise")
      .def_property_readonly("neighbours", [](const Result& r) { return array_attr(r, "neighbours"); },
                             "(m, 3) int32: neighbour j lies opposite vertex j; -1 on the boundary")
      .def_property_readonly("segments", [](const Result& r) { return array_attr(r, "segments"); },
                             "(k, 2) uint32: the subsegments (input segments as split by refinement)")
      .def_property_readonly("segment_markers", [](const Result& r) { return array_attr(r, "segment_markers"); },
                             "(k,) int32: each subsegment's marker (its segment's, or 1 on the boundary if that is 0)")
      .def_property_readonly("vertex_markers", [](const Result& r) { return array_attr(r, "vertex_markers"); },
                             "(n,) int32: Triangle's boundary markers (input marker, else a marked segment's, "
                             "else 1 on the boundary, else 0)")
      .def_property_readonly("vertex_attributes", [](const Result& r) { return array_attr(r, "vertex_attributes"); },
                             "(n, k) float64: the input's vertex attributes, interpolated at Steiner points")
      .def_property_readonly("triangle_attributes",
                             [](const Result& r) { return array_attr(r, "triangle_attributes"); },
                             "(m,) float64: the region attribute of each triangle (0 outside every region)")
      .def_property_readonly("num_input_vertices", [](const Result& r) { return array_attr(r, "num_input_vertices"); })
      .def_readonly("stats", &Result::stats)
      .def_readonly("check", &Result::check, "the checker's verdict (a dict) when refine(check=True), else None")
      .def("__repr__", [](const Result& r) {
        return "<gdmr.Result: " + std::string(py::str(r.stats["triangles"])) + " triangles, " +
               std::string(py::str(r.stats["vertices"])) + " vertices, stop: " +
               std::string(py::str(r.stats["stop"])) + ">";
      });

  py::class_<Mesher>(m, "Mesher",
                     ("Step-and-observe meshing: Mesher(vertices, segments=None, holes=None, regions=None, **options) "
                      "validates and triangulates; step() runs one refinement iteration; run() the rest.\n" +
                      std::string(kOptionsDoc)).c_str())
      .def(py::init([](const py::object& vertices, const py::object& segments, const py::object& holes,
                       const py::object& regions, const py::kwargs& kw) {
             const Keywords k = parse_keywords("Mesher", kw, false);
             return make_mesher(input_of(vertices, segments, holes, regions, k), k.opt);
           }),
           py::arg("vertices"), py::arg("segments") = py::none(), py::arg("holes") = py::none(),
           py::arg("regions") = py::none())
      .def("step", [](Mesher& me) {
             py::gil_scoped_release nogil;
             return me.step();
           },
           "One refinement iteration; False once refinement has stopped (or none was asked for).")
      .def_property_readonly("done", &Mesher::done)
      .def_property_readonly("last_iteration",
                             [](const Mesher& me) -> py::object {
                               const auto& per = me.report().per_iteration;
                               if (per.empty()) return py::none();
                               return iteration_dict(per.back());
                             },
                             "the last iteration's numbers (a dict), None before the first")
      .def_property_readonly("iterations",
                             [](const Mesher& me) {
                               py::list l;
                               for (const IterationStats& it : me.report().per_iteration) l.append(iteration_dict(it));
                               return l;
                             })
      .def("run", [](Mesher& me, const py::object& progress) { run(me, progress); }, py::arg("progress") = py::none(),
           "Runs the remaining iterations. progress(iteration_dict) is called after each; returning False stops.")
      .def("result", [](Mesher& me, bool check) { return make_result(me, check); }, py::arg("check") = false,
           "The mesh now (also mid-run), as a gdmr.Result; check=True adds the checker's verdict.")
      .def("stats", [](Mesher& me) {
             MeshStats s;
             {
               py::gil_scoped_release nogil;
               s = me.stats();
             }
             return stats_dict(s);
           })
      .def("check", [](Mesher& me) {
             CheckReport c;
             {
               py::gil_scoped_release nogil;
               c = me.check();
             }
             return check_dict(c);
           },
           "The independent checker: structure, Delaunay, conformity, area, and the bounds once refinement converged.")
      .def_property_readonly("backend", [](Mesher& me) { return me.backend().name(); });

  m.def("refine",
        [](const py::object& vertices, const py::object& segments, const py::object& holes, const py::object& regions,
           const py::kwargs& kw) {
          const Keywords k = parse_keywords("refine", kw, true);
          Mesher me = make_mesher(input_of(vertices, segments, holes, regions, k), k.opt);
          run(me, k.progress);
          return make_result(me, k.check);
        },
        py::arg("vertices"), py::arg("segments") = py::none(), py::arg("holes") = py::none(),
        py::arg("regions") = py::none(),
        ("Meshes a domain and refines it: refine(vertices, segments=None, holes=None, regions=None, **options) -> "
         "gdmr.Result. vertices may instead be a gdmr.Input (read_poly). Also: progress=callable(dict) -> False "
         "to stop; check=True runs the independent checker into Result.check.\n" +
         std::string(kOptionsDoc)).c_str());

  add_triangulate(m);
  m.def("backend_names", &backend_names, "The names backend= accepts.");
  m.def("list_devices", &list_devices_text, "The Vulkan devices, and whether gdmr can use each (gdmr --list-devices).");
}
