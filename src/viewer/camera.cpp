#include "camera.h"

#include <algorithm>
#include <cmath>

namespace gdmr {

void Camera::fit(const WorldBox& box, const PixelRect& view) {
  view_ = view;
  if (!box.valid()) return;
  cx_ = 0.5 * (box.x0 + box.x1);
  cy_ = 0.5 * (box.y0 + box.y1);
  const double w = std::max(box.x1 - box.x0, 1e-300), h = std::max(box.y1 - box.y0, 1e-300);
  ppu_ = 0.94 * std::min(view.w / w, view.h / h);  // 3% margin on each side
}

void Camera::pan(double dx, double dy) {
  cx_ -= dx / ppu_;
  cy_ += dy / ppu_;  // pixel rows grow downwards, world y upwards
}

void Camera::zoom_at(double px, double py, double factor) {
  double wx, wy;
  world_at(px, py, wx, wy);
  ppu_ = std::clamp(ppu_ * factor, 1e-300, 1e300);
  const double vx = view_.x + 0.5 * view_.w, vy = view_.y + 0.5 * view_.h;
  cx_ = wx - (px - vx) / ppu_;
  cy_ = wy + (py - vy) / ppu_;
}

void Camera::set_view(const PixelRect& view) { view_ = view; }

void Camera::world_at(double px, double py, double& wx, double& wy) const {
  const double vx = view_.x + 0.5 * view_.w, vy = view_.y + 0.5 * view_.h;
  wx = cx_ + (px - vx) / ppu_;
  wy = cy_ - (py - vy) / ppu_;
}

void Camera::pixel_at(double wx, double wy, double& px, double& py) const {
  px = view_.x + 0.5 * view_.w + (wx - cx_) * ppu_;
  py = view_.y + 0.5 * view_.h - (wy - cy_) * ppu_;
}

ClipTransform Camera::transform(double fb_width, double fb_height) const {
  // pixel = view centre + (p - c) * ppu (y flipped); clip = pixel * 2 / size - 1.
  ClipTransform t;
  t.cx = cx_;
  t.cy = cy_;
  t.sx = static_cast<float>(2.0 * ppu_ / fb_width);
  t.sy = static_cast<float>(-2.0 * ppu_ / fb_height);
  t.ox = static_cast<float>(2.0 * (view_.x + 0.5 * view_.w) / fb_width - 1.0);
  t.oy = static_cast<float>(2.0 * (view_.y + 0.5 * view_.h) / fb_height - 1.0);
  return t;
}

}  // namespace gdmr
