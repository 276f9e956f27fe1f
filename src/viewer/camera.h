// The 2-D view: which world point sits at the centre of the mesh viewport and how many pixels a world unit spans.
// Kept in double so a deep zoom into a large domain stays exact; the shaders get the centre in double too and
// subtract before rounding to float (draw_common.glsl).
#pragma once

namespace gdmr {

// A rectangle of the framebuffer in pixels (the part not covered by the side panel).
struct PixelRect {
  double x = 0, y = 0, w = 1, h = 1;
  bool operator==(const PixelRect&) const = default;
};

struct WorldBox {
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1;
  bool valid() const { return x1 >= x0 && y1 >= y0; }
};

// What the vertex shaders need: clip = (p - centre) * scale + offset.
struct ClipTransform {
  double cx = 0, cy = 0;
  float sx = 1, sy = -1, ox = 0, oy = 0;
};

class Camera {
 public:
  // Shows all of `box` inside `view`, with a small margin.
  void fit(const WorldBox& box, const PixelRect& view);
  // Moves the picture by (dx, dy) pixels (a mouse drag).
  void pan(double dx, double dy);
  // Scales by `factor` keeping the world point under pixel (px, py) where it is (zoom toward the cursor).
  void zoom_at(double px, double py, double factor);
  // The viewport the camera centres on; keeps the world point at its centre when the viewport moves.
  void set_view(const PixelRect& view);

  ClipTransform transform(double fb_width, double fb_height) const;
  double pixels_per_unit() const { return ppu_; }
  const PixelRect& view() const { return view_; }
  void world_at(double px, double py, double& wx, double& wy) const;
  void pixel_at(double wx, double wy, double& px, double& py) const;
  bool operator==(const Camera&) const = default;

 private:
  PixelRect view_;
  double cx_ = 0, cy_ = 0;  // world point at the viewport's centre
  double ppu_ = 1;          // pixels per world unit
};

}  // namespace gdmr
