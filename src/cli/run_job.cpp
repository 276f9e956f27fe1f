#include "run_job.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "api/mesh_arrays.h"
#include "api/pipeline.h"
#include "check/checker.h"
#include "check/quality_stats.h"
#include "api/backend_select.h"
#include "interrupt.h"
#include "progress.h"
#include "existing_mesh_input.h"
#include "io/msh_writer.h"
#include "io/stats_json.h"
#include "io/svg_writer.h"
#include "io/triangle_writer.h"
#include "io/vertex_attributes.h"
#include "io/vtu_writer.h"

namespace gdmr {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string plural(uint64_t n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// Summary lines: a fixed-width label, then the facts.
void say(std::ostream& out, bool on, const std::string& label, const std::string& text) {
  if (!on) return;
  std::string l = label;
  l.resize(std::max<size_t>(l.size(), 12), ' ');
  out << l << ' ' << text << '\n' << std::flush;  // keep the order with progress lines on stderr
}

void warn_all(std::ostream& err, bool on, const std::vector<std::string>& warnings) {
  if (!on) return;
  for (const std::string& w : warnings) err << "gdmr: warning: " << w << '\n';
}

// What the refinement line says, and whether the requested bounds can be expected to hold.
std::string describe_stop(const RefineReport& r, const RefineOptions& ro, bool& bounds_hold) {
  const std::string iters = plural(r.iterations, "iteration", "iterations");
  bounds_hold = false;
  switch (r.stop) {
    case StopReason::kConverged:
      bounds_hold = meets_bounds(r);
      return iters + ", converged: " + r.stop_message;
    case StopReason::kMeanQuality:
      return iters + ", stopped: mean quality " + fmt("%.4f", r.final.mean_quality) + " reached --mean-quality " +
             fmt("%g", ro.mean_quality_stop);
    case StopReason::kSteinerCap:
      return iters + ", STOPPED EARLY: Steiner point cap of " + std::to_string(ro.max_steiner) +
             " reached (-S); " + plural(r.final.poor, "poor triangle remains", "poor triangles remain");
    case StopReason::kIterationCap:
      return iters + ", STOPPED EARLY: iteration cap of " + std::to_string(ro.max_iterations) +
             " reached (--max-iterations); " + plural(r.final.poor, "poor triangle remains", "poor triangles remain");
    case StopReason::kAborted:
      return iters + ", aborted: " + r.stop_message;
    case StopReason::kResourceLimit:
    case StopReason::kNotConverging:
      return iters + ", STOPPED EARLY: " + r.stop_message + "; " +
             plural(r.final.poor, "poor triangle remains", "poor triangles remain");
  }
  return iters;
}

// Whether refinement stopped before the requested bounds held for a reason the user did not ask for: a cap or a
// resource limit, or poor triangles left that no insertion can fix (points doubles cannot place) without -Y/-YY
// forbidding the splits. Such a run writes no mesh unless --partial, and exits with kExitStoppedEarly.
// (--mean-quality is a stop rule the user chose: its mesh is written, marked as not meeting the bounds.)
bool stopped_before_bounds(const RefineReport& r, const RefineOptions& ro) {
  if (r.stop == StopReason::kMeanQuality) return false;
  if (r.stop == StopReason::kConverged) return r.final.poor > 0 && ro.no_boundary_steiner == 0;
  return true;
}

}  // namespace

int run_job(const CliOptions& o, std::ostream& out, std::ostream& err) {
  const auto t_start = Clock::now();
  const bool talk = !o.quiet;
  warn_all(err, talk, o.notes);

  // The pipeline is the API's (api/pipeline.h, the stages gdmr::Mesher runs); this drives it stage by stage so
  // each stage's warnings and summary line come out before the next one starts, or fails. The backend is created
  // first: a wrong --backend fails before the input is read.
  std::unique_ptr<Pipeline> pipeline;
  try {
    pipeline = std::make_unique<Pipeline>(mesh_options_from(o));
  } catch (const OptionError& e) {
    throw UsageError(e.what());  // an unavailable backend is a usage error (exit 2)
  }
  Pipeline& p = *pipeline;

  // --- read and validate -------------------------------------------------------------------------------------
  // -r: the existing mesh, made ready for refinement (triangulate/existing_mesh.h), else the .poly or .node.
  p.read(o.refine_mesh ? MeshSource::from_existing_mesh(existing_mesh_files(o))
                       : MeshSource::from_file(o.input, o.input_is_node));
  const Pslg& pslg = p.input();
  warn_all(err, talk, p.input_warnings());
  if (o.refine_mesh) {
    say(out, talk, "input", describe_existing_input(existing_mesh_files(o), p.existing(), pslg));
  } else {
    std::string text = o.input + ": " + plural(pslg.points.size(), "vertex", "vertices");
    if (!o.input_is_node)
      text += ", " + plural(pslg.segments.size(), "segment", "segments") + ", " +
              plural(pslg.holes.size(), "hole", "holes") + ", " + plural(pslg.regions.size(), "region", "regions");
    say(out, talk, "input", text);
  }

  // --- initial triangulation ---------------------------------------------------------------------------------
  p.triangulate();
  warn_all(err, talk, p.triangulation_warnings());
  const char* kind = o.conforming          ? "conforming Delaunay"
                     : pslg.segments.empty() ? "Delaunay, convex hull of the vertices"
                                             : "constrained Delaunay";
  if (o.refine_mesh)
    say(out, talk, "reconstruct", describe_reconstruction(p.mesh().num_triangles(), p.existing()));
  else
    say(out, talk, "triangulate",
        plural(p.mesh().num_triangles(), "triangle", "triangles") + " (" + kind + "), " +
            format_seconds(p.seconds_triangulate()));

  // --- refinement ----------------------------------------------------------------------------------------------
  p.build_sizing();
  const RefineOptions& ropt = p.refine_options();
  if (const auto sz = p.sizing())
    say(out, talk, "sizing",
        "edge lengths " + fmt("%.4g", sz->min_h) + " .. " + fmt("%.4g", sz->max_h) + ", gradation " +
            fmt("%g", o.gradation) + ", " + std::to_string(sz->nx) + " x " + std::to_string(sz->ny) + " grid");
  RefineReport report = p.report();  // "no refinement requested" unless it runs
  bool bounds_hold = true;
  bool stopped_early = false;
  double s_refine = 0;
  if (o.refines()) {
    Progress progress(err, talk, o.verbose >= 2);
    p.start_refinement();
    say(out, talk && o.verbose >= 1 && !p.auto_note().empty(), "backend", p.auto_note());
    // Ctrl-C stops at the end of the iteration (interrupt.h).
    report = p.run([&](const IterationStats& it) { return progress(it) && !interrupted(); });
    s_refine = p.seconds_refine();
    stop_if_interrupted();
    say(out, talk, "refine",
        p.backend().name() + " backend, " + describe_stop(report, ropt, bounds_hold) + ", " +
            format_seconds(s_refine));
    const CoarsenReport& c = report.coarsen;
    if (c.ran)
      say(out, talk, "coarsen",
          plural(c.removed + c.collapsed, "Steiner point", "Steiner points") + " fewer (" +
              plural(c.removed, "removed", "removed") + ", " + plural(c.collapsed, "pair", "pairs") +
              " collapsed into one), " + std::to_string(c.triangles_before) + " -> " +
              plural(c.triangles_after, "triangle", "triangles") + ", every bound kept, " +
              format_seconds(c.seconds));
    stopped_early = stopped_before_bounds(report, ropt);
    if (stopped_early && o.partial)
      say(out, talk, "note", "the mesh so far is written (--partial), marked as not meeting the requested bounds");
    else if (stopped_early)
      err << "gdmr: refinement stopped before meeting the requested bounds (" << report.stop_message
          << "): no mesh is written; --partial writes the mesh so far\n";
    else if (!bounds_hold)
      say(out, talk, "note", "the mesh is written; it does not meet the requested bounds");
    if (report.exempt_triangles > 0)
      say(out, talk, "note",
          plural(report.exempt_triangles, "skinny triangle was", "skinny triangles were") +
              " left next to small input angles (segments meeting below " + fmt("%g", ropt.shell_angle_deg) +
              " deg) on purpose: no refinement can remove them");
    if (report.stop == StopReason::kConverged && report.final.poor > 0)
      say(out, talk, "note",
          plural(report.final.poor, "triangle", "triangles") +
              (ropt.no_boundary_steiner
                   ? " still break the bounds: the Steiner points they need are forbidden by -Y/-YY"
                   : " still break the bounds: the points that would fix them cannot be placed in doubles (input "
                     "features only a few units in the last place of their coordinates apart)"));
  }
  const Mesh& mesh = p.mesh();  // the refined mesh (after run(), the pipeline's own, not a snapshot)
  const double s_read = p.seconds_read(), s_tri = p.seconds_triangulate();

  // --- output --------------------------------------------------------------------------------------------------
  const auto t = Clock::now();
  TriangleOutputOptions wopt;
  wopt.zero_based = o.zero_based;
  wopt.write_node = !o.no_node;
  wopt.write_ele = !o.no_ele;
  wopt.write_poly = (o.pslg || o.convex_hull) && !o.no_poly;  // Triangle writes a .poly for -p and -c only
  wopt.write_edges = o.edges;
  wopt.write_neigh = o.neighbours;
  wopt.region_attributes = o.region_attributes && o.pslg;  // as Triangle: -A needs a PSLG's regions
  if (o.refines() && !bounds_hold)
    wopt.comment = "gdmr: this mesh does not meet the requested bounds: " + report.stop_message;
  const bool write_mesh = !stopped_early || o.partial;
  if (o.refine_mesh) wopt.region_attributes = p.existing().triangle_attributes;
  wopt.boundary_markers = !o.no_boundary_markers;
  wopt.jettison = o.jettison;
  const std::vector<double> attributes = vertex_attributes(mesh, pslg, p.initial_mesh());
  wopt.vertex_attributes = &attributes;
  // -o2: the midpoint nodes, shared by .node/.ele, MSH and VTU (io/second_order.h).
  const SecondOrderNodes second_order = o.second_order && write_mesh ? second_order_nodes(mesh) : SecondOrderNodes{};
  const SecondOrderNodes* so = o.second_order ? &second_order : nullptr;
  wopt.second_order = so;  // -r carries the .ele's attributes on
  p.show_attribute_regions();  // -r with .area: the files show attributes, not area regions
  std::vector<std::string> files;
  stop_if_interrupted();
  if (write_mesh) files = write_triangle_files(o.output_base, mesh, pslg, wopt);
  stop_if_interrupted(files);
  if (write_mesh && !o.vtu.empty()) {
    VtuOptions vopt;
    vopt.vertex_attributes = &attributes;
    vopt.num_attributes = pslg.num_point_attrs;
    vopt.second_order = so;
    write_vtu(o.vtu, mesh, &pslg, vopt);
    files.push_back(o.vtu);
  }
  if (write_mesh && !o.msh.empty()) {
    write_msh(o.msh, mesh, MshVersion::k41, so);
    files.push_back(o.msh);
  }
  if (write_mesh && !o.msh22.empty()) {
    write_msh(o.msh22, mesh, MshVersion::k22, so);
    files.push_back(o.msh22);
  }
  if (write_mesh && !o.svg.empty()) {
    write_svg(o.svg, mesh, SvgOptions{});
    files.push_back(o.svg);
  }
  if (write_mesh && !o.png.empty()) {
    write_png(o.png, mesh, SvgOptions{});
    files.push_back(o.png);
  }
  p.restore_area_regions();  // --check tests the per-triangle bounds
  double s_write = since(t);
  if (!o.stats.empty()) {
    write_stats_json(o.stats, mesh, report, ropt, p.backend().name(), o.input, s_read, s_tri, s_write);
    files.push_back(o.stats);
    s_write = since(t);
  }
  stop_if_interrupted(files);  // a Ctrl-C while writing: no partial set of files is left

  // --- summary -------------------------------------------------------------------------------------------------
  if (talk) {
    const QualityStats qs = quality_stats(mesh);
    say(out, true, "mesh",
        plural(mesh.num_triangles(), "triangle", "triangles") + ", " +
            plural(mesh.num_vertices(), "vertex", "vertices") + " (" +
            plural(mesh.num_steiner(), "Steiner point", "Steiner points") + "), " +
            plural(count_subsegments(mesh), "subsegment", "subsegments"));
    std::string q = "min angle " + fmt("%.2f", qs.min_angle_deg) + " deg";
    if (ropt.quality) q += " (bound " + fmt("%g", ropt.min_angle_deg) + ")";
    q += ", max angle " + fmt("%.2f", qs.max_angle_deg) + " deg, mean quality " + fmt("%.4f", qs.mean_quality) +
         ", largest area " + fmt("%.6g", qs.max_area);
    say(out, true, "quality", q);
    std::string list;
    for (const std::string& f : files) list += (list.empty() ? "" : " ") + f;
    if (!write_mesh) list = "(no mesh: refinement stopped before meeting the bounds)" + (list.empty() ? "" : " " + list);
    say(out, true, "output", list.empty() ? "(no files: -N -E -P)" : list);
    say(out, true, "time",
        "read " + format_seconds(s_read) + ", triangulate " + format_seconds(s_tri) + ", refine " +
            format_seconds(s_refine) +
            (report.coarsen.ran ? ", coarsen " + format_seconds(report.coarsen.seconds) : std::string()) + ", write " + format_seconds(s_write) + ", total " +
            format_seconds(since(t_start)));
    if (o.verbose >= 1) {
      if (o.refines()) {
        say(out, true, "phases",
            "classify " + format_seconds(report.seconds_classify) + ", select " +
                format_seconds(report.seconds_select) + ", insert " + format_seconds(report.seconds_insert) +
                ", flip " + format_seconds(report.seconds_flip) +
                (report.resident_submits ? ", resident loop " + format_seconds(report.seconds_resident) + " in " +
                                               std::to_string(report.resident_submits) + " submits"
                                         : ""));
        say(out, true, "census",
            "before: " + std::to_string(report.initial.poor) + " poor, mean quality " +
                fmt("%.4f", report.initial.mean_quality) + "; after: " + std::to_string(report.final.poor) +
                " poor, " + std::to_string(report.final.exempt) + " exempt, mean quality " +
                fmt("%.4f", report.final.mean_quality));
      }
      out << '\n' << format_quality_stats(qs);
    }
    if (o.profile) out << "GPU time per pass (" << p.backend().name() << "):\n" << backend_profile_text(p.backend());
  }

  // --- check ---------------------------------------------------------------------------------------------------
  const int status = stopped_early && !o.partial ? kExitStoppedEarly : 0;
  if (!o.check) return status;
  // The API's --check options (Pipeline::check_options): the bounds only when they can be expected to hold.
  const CheckOptions copt = p.check_options();
  const bool check_bounds = o.refines() && bounds_hold && o.no_boundary_steiner == 0;
  const CheckReport cr = p.check();
  if (!cr.ok) {
    err << "gdmr: check FAILED: " << plural(cr.num_errors, "problem", "problems") << '\n';
    for (const std::string& e : cr.errors) err << "  " << e << '\n';
    if (cr.num_errors > cr.errors.size()) err << "  ... and " << (cr.num_errors - cr.errors.size()) << " more\n";
    return 3;
  }
  std::string verdict = "ok: valid, Delaunay";
  if (copt.conforming) verdict += " (conforming)";
  // A domain of 1e-300 or 1e300 has an area doubles cannot hold (1e-600, 1e600): there is nothing to compare.
  if (p.domain_area() > 0 && std::isfinite(p.domain_area()))
    verdict += ", conforms to the input, area " + fmt("%.10g", cr.area) + " as expected";
  else
    verdict += ", conforms to the input (its area is beyond double range at this scale: not compared)";
  if (copt.min_angle_deg > 0)
    verdict += ", every angle >= " + fmt("%g", copt.min_angle_deg) + " deg" +
               (cr.exempt_triangles ? " except " + plural(cr.exempt_triangles, "exempt triangle", "exempt triangles")
                                    : std::string());
  if (copt.max_area > 0 || copt.regional_areas || copt.sizing) verdict += ", area bounds met";
  if (o.refines() && !check_bounds) verdict += " (the requested bounds were not checked: refinement stopped early or -Y)";
  say(out, talk, "check", verdict);
  return status;
}

}  // namespace gdmr
