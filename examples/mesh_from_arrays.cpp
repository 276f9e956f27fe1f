// Meshes a square plate with a square hole, built from arrays, through gdmr's C++ API: a 30-degree angle bound,
// an area bound, progress after every iteration, then the mesh's numbers and the independent checker's verdict.
//   mesh_from_arrays [cpu|vulkan|cuda|auto]
#include <cstdio>
#include <exception>
#include <vector>

#include <gdmr/gdmr.h>

int main(int argc, char** argv) {
  // Outer square (marker 1) and the hole's boundary (marker 2), counter-clockwise; the hole point sits inside.
  const std::vector<double> vertices = {0, 0, 1, 0, 1, 1, 0, 1, 0.4, 0.4, 0.6, 0.4, 0.6, 0.6, 0.4, 0.6};
  const std::vector<int64_t> segments = {0, 1, 1, 2, 2, 3, 3, 0, 4, 5, 5, 6, 6, 7, 7, 4};
  const std::vector<int> markers = {1, 1, 1, 1, 2, 2, 2, 2};
  const std::vector<double> holes = {0.5, 0.5};

  gdmr::PslgArrays input;
  input.vertices = vertices;
  input.segments = segments;
  input.segment_markers = markers;
  input.holes = holes;

  gdmr::MeshOptions opt;
  opt.min_angle_deg = 30;
  opt.max_area = 0.002;
  opt.backend = argc > 1 ? argv[1] : "cpu";

  try {
    gdmr::Mesher mesher(gdmr::pslg_from_arrays(input), opt);
    mesher.run([](const gdmr::IterationStats& it) {
      std::printf("iteration %u: %llu triangles, %llu inserted\n", it.iteration,
                  static_cast<unsigned long long>(it.triangles), static_cast<unsigned long long>(it.winners));
      return true;  // false would stop here
    });
    const gdmr::MeshStats s = mesher.stats();
    const gdmr::MeshArrays mesh = mesher.arrays();
    std::printf("backend %s\n", s.backend.c_str());
    std::printf("stop %s: %s\n", gdmr::to_string(s.refine.stop), s.refine.stop_message.c_str());
    std::printf("mesh %zu triangles, %zu vertices, %zu subsegments\n", mesh.num_triangles(), mesh.num_vertices(),
                mesh.num_segments());
    std::printf("quality min angle %.4f deg, largest area %.6g, total area %.10g\n", s.quality.min_angle_deg,
                s.quality.max_area, s.quality.total_area);
    const gdmr::CheckReport check = mesher.check();
    std::printf("check %s\n", check.ok ? "ok" : check.summary().c_str());
    return check.ok ? 0 : 3;
  } catch (const gdmr::InputError& e) {
    std::fprintf(stderr, "bad input: %s\n", e.what());
  } catch (const gdmr::OptionError& e) {
    std::fprintf(stderr, "bad option: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  }
  return 1;
}
