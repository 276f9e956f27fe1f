// Checks gdmr-viewer screenshots pixel by pixel (the viewer_screenshot test, tests/test_viewer.sh):
//
//   gdmr_viewer_png_check [--panel PX] shows   A.png           A shows a mesh
//   gdmr_viewer_png_check [--panel PX] refines A.png B.png     both show a mesh, and B is A refined further
//   gdmr_viewer_png_check [--panel PX] same    A.png B.png     both show a mesh, the same one
//
// Only the part right of the side panel (PX columns, default 0) is the view. A picture shows a mesh when at least
// 10% of the view carries colours of the smallest-angle ramp (io/svg_writer.h's min_angle_colour: the engine's own
// definition, not the shader's copy), at least 90% of what is neither background nor black does, at least 3% is
// the light grey background (the domain was fitted into the view, not smeared over it) and some pixels are black
// (input segments). With PX > 0 the panel must be drawn too: most of its pixels dark (ImGui's dark theme).
// "refines": B differs from A in at least 10% of the view and the mean smallest angle read back from the colours
// rose by at least 5 degrees, so the pictures show refinement, not merely something different.
// "same": at most 0.1% of the view differs (the cpu and vulkan backends build identical meshes).
// Exit status: 0 pass, 1 a check failed, 2 bad arguments or unreadable file.
#include <stb_image.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "io/svg_writer.h"

namespace {

struct Image {
  int w = 0, h = 0;
  std::vector<unsigned char> rgb;
  const unsigned char* at(int x, int y) const { return &rgb[(size_t(y) * w + x) * 3]; }
};

bool load(const char* path, Image& img) {
  int n = 0;
  unsigned char* p = stbi_load(path, &img.w, &img.h, &n, 3);
  if (!p) return false;
  img.rgb.assign(p, p + size_t(img.w) * img.h * 3);
  stbi_image_free(p);
  return true;
}

// The ramp sampled every 0.1 degree: flat-shaded triangles carry exactly one of these colours, up to rounding.
struct Ramp {
  std::vector<gdmr::Rgb> colour;
  Ramp() {
    for (int i = 0; i <= 600; ++i) colour.push_back(gdmr::min_angle_colour(i / 10.0));
  }
  // The angle whose colour is within 4 per channel of (r, g, b), or -1.
  double angle_of(const unsigned char* c) const {
    int best = -1, best_d = 1 << 30;
    for (size_t i = 0; i < colour.size(); ++i) {
      const int dr = c[0] - colour[i].r, dg = c[1] - colour[i].g, db = c[2] - colour[i].b;
      if (std::abs(dr) > 4 || std::abs(dg) > 4 || std::abs(db) > 4) continue;
      const int d = dr * dr + dg * dg + db * db;
      if (d < best_d) best_d = d, best = static_cast<int>(i);
    }
    return best < 0 ? -1 : best / 10.0;
  }
};

struct Census {
  double mesh = 0, background = 0, black = 0, other = 0, panel_dark = 0;
  double mean_angle = 0;
};

Census census(const Image& img, int panel, const Ramp& ramp) {
  Census c;
  double n = 0, angle_sum = 0, panel_n = 0;
  for (int y = 0; y < img.h; ++y)
    for (int x = 0; x < img.w; ++x) {
      const unsigned char* p = img.at(x, y);
      if (x < panel) {
        ++panel_n;
        c.panel_dark += (p[0] + p[1] + p[2]) < 3 * 90;
        continue;
      }
      ++n;
      if (std::abs(p[0] - 232) <= 2 && std::abs(p[1] - 232) <= 2 && std::abs(p[2] - 232) <= 2) {
        ++c.background;
      } else if (p[0] < 40 && p[1] < 40 && p[2] < 40) {
        ++c.black;
      } else if (const double a = ramp.angle_of(p); a >= 0) {
        ++c.mesh;
        angle_sum += a;
      } else {
        ++c.other;  // markers, or something that should not be there
      }
    }
  c.mean_angle = c.mesh ? angle_sum / c.mesh : 0;
  c.mesh /= n;
  c.background /= n;
  c.black /= n;
  c.other /= n;
  c.panel_dark = panel_n ? c.panel_dark / panel_n : 0;
  return c;
}

int failures = 0;
void expect(bool ok, const std::string& what) {
  std::printf("  %s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  failures += !ok;
}

std::string pct(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f%%", 100 * f);
  return b;
}

bool check_one(const char* path, const Image& img, int panel, const Census& c) {
  std::printf("%s: %dx%d, mesh %s, background %s, black %s, other %s, mean smallest angle %.1f deg", path, img.w,
              img.h, pct(c.mesh).c_str(), pct(c.background).c_str(), pct(c.black).c_str(), pct(c.other).c_str(),
              c.mean_angle);
  if (panel) std::printf(", panel dark %s", pct(c.panel_dark).c_str());
  std::printf("\n");
  const int before = failures;
  expect(c.mesh >= 0.10, "at least 10% of the view shows triangles in quality-ramp colours");
  expect(c.mesh >= 9 * c.other, "at least 90% of the non-background, non-black pixels are ramp colours");
  expect(c.background >= 0.03, "at least 3% of the view is background");
  expect(c.black >= 0.0005, "input segments (black) are drawn");
  if (panel) expect(c.panel_dark >= 0.5, "the side panel is drawn (mostly dark)");
  return failures == before;
}

double differing(const Image& a, const Image& b, int panel) {
  double differ = 0, n = 0;
  for (int y = 0; y < a.h; ++y)
    for (int x = panel; x < a.w; ++x) {
      const unsigned char *p = a.at(x, y), *q = b.at(x, y);
      ++n;
      differ += std::abs(p[0] - q[0]) > 30 || std::abs(p[1] - q[1]) > 30 || std::abs(p[2] - q[2]) > 30;
    }
  return differ / n;
}

int usage() {
  std::fprintf(stderr, "usage: gdmr_viewer_png_check [--panel PX] shows A.png | refines A.png B.png | same A.png B.png\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  int panel = 0;
  std::vector<std::string> words;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--panel" && i + 1 < argc)
      panel = std::atoi(argv[++i]);
    else
      words.push_back(a);
  }
  if (words.empty()) return usage();
  const std::string mode = words[0];
  const std::vector<std::string> files(words.begin() + 1, words.end());
  if (!((mode == "shows" && files.size() == 1) || ((mode == "refines" || mode == "same") && files.size() == 2)))
    return usage();
  const Ramp ramp;
  std::vector<Image> imgs(files.size());
  std::vector<Census> cs;
  for (size_t i = 0; i < files.size(); ++i) {
    if (!load(files[i].c_str(), imgs[i])) {
      std::fprintf(stderr, "gdmr_viewer_png_check: cannot read %s: %s\n", files[i].c_str(), stbi_failure_reason());
      return 2;
    }
    if (imgs[i].w <= panel) {
      std::fprintf(stderr, "gdmr_viewer_png_check: %s is only %d pixels wide\n", files[i].c_str(), imgs[i].w);
      return 2;
    }
    cs.push_back(census(imgs[i], panel, ramp));
    check_one(files[i].c_str(), imgs[i], panel, cs.back());
  }
  if (files.size() == 2) {
    const Image &a = imgs[0], &b = imgs[1];
    if (a.w != b.w || a.h != b.h) {
      expect(false, "both pictures have the same size");
    } else {
      const double d = differing(a, b, panel);
      std::printf("%s vs %s: %s of the view differs, mean smallest angle %.1f -> %.1f deg\n", files[0].c_str(),
                  files[1].c_str(), pct(d).c_str(), cs[0].mean_angle, cs[1].mean_angle);
      if (mode == "refines") {
        expect(d >= 0.10, "at least 10% of the view changed between the pictures");
        expect(cs[1].mean_angle >= cs[0].mean_angle + 5, "the mean smallest angle rose by at least 5 degrees");
      } else {
        expect(d <= 0.001, "the views are the same (at most 0.1% of pixels differ)");
      }
    }
  }
  std::printf("%s\n", failures ? "FAILED" : "passed");
  return failures ? 1 : 0;
}
