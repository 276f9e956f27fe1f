#include "ui_panels.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/svg_writer.h"  // min_angle_colour: the ramp the shaders and the CLI's pictures use

namespace gdmr {

namespace {

ImU32 ramp(double deg) {
  const Rgb c = min_angle_colour(deg);
  return IM_COL32(c.r, c.g, c.b, 255);
}

double ratio_to_angle(double ratio) { return ratio > 0.5 ? std::asin(1.0 / (2.0 * ratio)) * 180.0 / M_PI : 60.0; }

void file_section(UiState& ui, const Session& s, UiActions& act) {
  ImGui::SetNextItemWidth(-70);
  const bool enter = ImGui::InputText("##path", &ui.open_path, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if ((ImGui::Button("Open", ImVec2(-1, 0)) || enter) && !ui.open_path.empty()) act.open = ui.open_path;
  ImGui::TextDisabled("or drop a .poly/.node here, or use Assets");
  if (s.loaded()) {
    ImGui::TextWrapped("%s", s.path().c_str());
    ImGui::Text("%zu vertices, %zu segments, %zu holes, %zu regions", s.pslg().points.size(),
                s.pslg().segments.size(), s.pslg().holes.size(), s.pslg().regions.size());
    if (!s.warnings().empty() && ImGui::TreeNode("warnings", "%zu input warnings", s.warnings().size())) {
      for (const std::string& w : s.warnings()) ImGui::TextWrapped("%s", w.c_str());
      ImGui::TreePop();
    }
  }
}

void controls_section(UiState& ui, const Session& s, UiActions& act) {
  const bool can_run = s.loaded() && !s.done();
  ImGui::BeginDisabled(!can_run);
  if (ImGui::Button(ui.running ? "Pause" : "Run", ImVec2(80, 0))) ui.running = !ui.running;
  ImGui::SameLine();
  if (ImGui::Button("Step", ImVec2(80, 0))) act.step = true;
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!s.loaded());
  if (ImGui::Button("Restart", ImVec2(80, 0))) act.restart = true;
  ImGui::EndDisabled();
  if (!s.loaded()) {
    ImGui::TextDisabled("no input open");
    return;
  }
  const RefineReport& r = s.report();
  if (s.done()) {
    ImGui::TextColored(ImVec4(0.5f, 1, 0.5f, 1), "stopped after %u iterations (%s)", r.iterations, to_string(r.stop));
    ImGui::TextWrapped("%s", r.stop_message.c_str());
    const CoarsenReport& c = s.coarsen_report();
    if (c.ran)
      ImGui::TextWrapped("coarsened: %llu -> %llu triangles (%llu points removed, %llu pairs collapsed), %.1f ms",
                         (unsigned long long)c.triangles_before, (unsigned long long)c.triangles_after,
                         (unsigned long long)c.removed, (unsigned long long)c.collapsed, 1000 * c.seconds);
  } else {
    ImGui::Text("iteration %u, %s", r.iterations, ui.running ? "running" : "paused");
  }
  ImGui::Text("backend: %s", s.backend_name().c_str());
}

void settings_section(UiState& ui, const Session& s) {
  SessionSettings& e = ui.edit;
  RefineOptions& r = e.refine;
  int backend = e.backend == BackendChoice::kVulkan ? 0 : 1;
  ImGui::RadioButton("vulkan", &backend, 0);
  ImGui::SameLine();
  ImGui::RadioButton("cpu (serial reference)", &backend, 1);
  e.backend = backend == 0 ? BackendChoice::kVulkan : BackendChoice::kCpu;
  ImGui::Checkbox("-q minimum angle", &r.quality);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1);
  ImGui::BeginDisabled(!r.quality);
  static const double kAngleLo = 0, kAngleHi = 40;  // above ~34 degrees refinement may not end (docs/CLI.md)
  ImGui::SliderScalar("##minangle", ImGuiDataType_Double, &r.min_angle_deg, &kAngleLo, &kAngleHi, "%.1f deg");
  ImGui::EndDisabled();
  ImGui::SetNextItemWidth(160);
  ImGui::InputDouble("-a max area (<= 0: none)", &r.max_area, 0, 0, "%.6g");
  ImGui::Checkbox("-a regional area bounds", &r.regional_areas);
  ImGui::Checkbox("concentric shells (off: --no-shells)", &r.concentric_shells);
  ImGui::SetNextItemWidth(160);
  ImGui::Combo("-Y", &r.no_boundary_steiner, "splits allowed\0-Y: none on boundary\0-YY: none on segments\0");
  ImGui::SetNextItemWidth(160);
  ImGui::InputScalar("-S max Steiner (-1: none)", ImGuiDataType_S64, &r.max_steiner);
  ImGui::SetNextItemWidth(160);
  ImGui::InputScalar("--max-iterations (-1)", ImGuiDataType_S64, &r.max_iterations);
  ImGui::SetNextItemWidth(160);
  ImGui::InputDouble("--mean-quality (<= 0: off)", &r.mean_quality_stop, 0, 0, "%.3f");
  ImGui::Checkbox("-D conforming Delaunay", &e.triangulate.conforming);
  ImGui::SameLine();
  ImGui::Checkbox("-c convex hull", &e.triangulate.convex_hull);
  r.min_angle_deg = std::clamp(r.min_angle_deg, 0.0, 59.9);
  r.max_steiner = std::max<int64_t>(r.max_steiner, -1);
  r.max_iterations = std::max<int64_t>(r.max_iterations, -1);
  if (r.mean_quality_stop > 1) r.mean_quality_stop = 1;
  if (s.loaded() && !(e == s.settings()))
    ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "changed: Restart applies them");
}

void mesh_section(const Session& s, const MeshDigest& d) {
  if (!s.loaded()) return;
  ImGui::Text("vertices   %u", s.num_vertices());
  ImGui::Text("triangles  %u", s.num_triangles());
  ImGui::Text("Steiner    %u", s.num_steiner());
  ImGui::Text("subsegment edge sides %u", d.segment_edges);
  ImGui::Separator();
  if (d.triangles)
    ImGui::Text("worst angle %.2f deg, mean quality %.4f", d.min_angle_deg, d.mean_quality);
  const RefineReport& r = s.report();
  if (s.done()) {
    const TriangleCensus& f = s.final_census();
    ImGui::Text("final census: %llu poor, %llu exempt, mean q %.4f", (unsigned long long)f.poor,
                (unsigned long long)f.exempt, f.mean_quality);
  } else if (!r.per_iteration.empty()) {
    // The census of the last classification, i.e. before that iteration's insertions.
    const IterationStats& it = r.per_iteration.back();
    if (it.segment_phase)
      ImGui::Text("last iteration split encroached subsegments");
    else if (it.poor)
      ImGui::Text("last classify: %llu poor, worst %.2f deg", (unsigned long long)it.poor,
                  ratio_to_angle(it.worst_ratio));
  } else {
    ImGui::Text("initial census: %llu poor, mean quality %.4f", (unsigned long long)r.initial.poor,
                r.initial.mean_quality);
  }
  if (d.candidates)
    ImGui::Text("candidates %u (%u splits), winners %u (%u splits)", d.candidates, d.split_candidates, d.winners,
                d.split_winners);
}

void legend_section(const UiState& ui) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float w = ImGui::GetContentRegionAvail().x, h = 14;
  const int steps = 60;
  for (int i = 0; i < steps; ++i) {
    const float x0 = p.x + w * i / steps, x1 = p.x + w * (i + 1) / steps;
    dl->AddRectFilled(ImVec2(x0, p.y), ImVec2(x1 + 1, p.y + h), ramp(i + 0.5));
  }
  ImGui::Dummy(ImVec2(w, h));
  for (int deg = 0; deg <= 60; deg += 10) {
    const float x = p.x + w * deg / 60.0f;
    char label[8];
    std::snprintf(label, sizeof label, "%d", deg);
    const float tw = ImGui::CalcTextSize(label).x;
    dl->AddText(ImVec2(std::clamp(x - tw / 2, p.x, p.x + w - tw), p.y + h + 1), IM_COL32(220, 220, 220, 255), label);
  }
  ImGui::Dummy(ImVec2(w, ImGui::GetTextLineHeight()));
  if (ui.edit.refine.quality)
    ImGui::TextDisabled("fill: each triangle's smallest angle; bound %.1f", ui.edit.refine.min_angle_deg);
  else
    ImGui::TextDisabled("fill: each triangle's smallest angle (degrees)");
  auto swatch = [&](ImU32 c, const char* text) {
    const ImVec2 q = ImGui::GetCursorScreenPos();
    const float r = ImGui::GetTextLineHeight() * 0.4f;
    dl->AddCircleFilled(ImVec2(q.x + r + 1, q.y + r + 2), r + 1, IM_COL32(0, 0, 0, 255));
    dl->AddCircleFilled(ImVec2(q.x + r + 1, q.y + r + 2), r * 0.7f, c);
    ImGui::Dummy(ImVec2(2 * r + 4, 2 * r));
    ImGui::SameLine();
    ImGui::TextUnformatted(text);
  };
  swatch(IM_COL32(0, 230, 255, 255), "segment split");
  ImGui::SameLine();
  swatch(IM_COL32(255, 0, 255, 255), "circumcentre");
  ImGui::SameLine();
  {
    const ImVec2 q = ImGui::GetCursorScreenPos();
    const float h = ImGui::GetTextLineHeight();
    dl->AddRectFilled(ImVec2(q.x, q.y + 0.5f * h - 1.5f), ImVec2(q.x + 14, q.y + 0.5f * h + 1.5f), IM_COL32(0, 0, 0, 255));
    ImGui::Dummy(ImVec2(16, h));
    ImGui::SameLine();
    ImGui::TextUnformatted("segment");
  }
  ImGui::TextDisabled("large: inserted, small: not picked by the MIS");
}

void histogram_section(const MeshDigest& d) {
  uint32_t peak = 1;
  for (uint32_t c : d.histogram) peak = std::max(peak, c);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float w = ImGui::GetContentRegionAvail().x, h = 72;
  dl->AddRectFilled(p, ImVec2(p.x + w, p.y + h), IM_COL32(30, 30, 34, 255));
  const float bw = w / kAngleBins;
  for (uint32_t b = 0; b < kAngleBins; ++b) {
    if (!d.histogram[b]) continue;
    // Square-root scale: bins holding a few skinny triangles still show next to a bin of millions.
    const float fh = h * std::sqrt(float(d.histogram[b]) / float(peak));
    dl->AddRectFilled(ImVec2(p.x + b * bw, p.y + h - std::max(fh, 1.0f)), ImVec2(p.x + (b + 1) * bw - 1, p.y + h),
                      ramp(b + 0.5));
  }
  ImGui::InvisibleButton("##hist", ImVec2(w, h));
  if (ImGui::IsItemHovered()) {
    const int b = std::clamp(int((ImGui::GetIO().MousePos.x - p.x) / bw), 0, int(kAngleBins) - 1);
    ImGui::SetTooltip("%d-%d deg: %u triangles", b, b + 1, d.histogram[b]);
  }
  ImGui::TextDisabled("triangles by smallest angle, sqrt scale (GPU)");
}

void timing_section(UiState& ui, const Session& s, const FrameStats& f) {
  if (s.loaded()) {
    const RefineReport& r = s.report();
    ImGui::SetNextItemWidth(140);
    ImGui::Combo("per iteration", &ui.plot_series, "total\0classify\0select\0insert\0flip\0");
    std::vector<float> ms;
    ms.reserve(r.per_iteration.size());
    for (const IterationStats& it : r.per_iteration) {
      const double parts[4] = {it.seconds_classify, it.seconds_select, it.seconds_insert, it.seconds_flip};
      const double v = ui.plot_series == 0 ? parts[0] + parts[1] + parts[2] + parts[3] : parts[ui.plot_series - 1];
      ms.push_back(static_cast<float>(1000 * v));
    }
    char overlay[64] = "";
    if (!ms.empty()) std::snprintf(overlay, sizeof overlay, "last %.2f ms", ms.back());
    ImGui::PlotLines("##iter", ms.data(), static_cast<int>(ms.size()), 0, overlay, 0.0f, FLT_MAX,
                     ImVec2(ImGui::GetContentRegionAvail().x, 70));
    ImGui::Text("%u iterations, %.0f ms in all:", r.iterations,
                1000 * (r.seconds_classify + r.seconds_select + r.seconds_insert + r.seconds_flip));
    ImGui::Text("  classify %.0f, select %.0f, insert %.0f, flip %.0f", 1000 * r.seconds_classify,
                1000 * r.seconds_select, 1000 * r.seconds_insert, 1000 * r.seconds_flip);
  }
  char overlay[64] = "";
  if (!f.frame_ms.empty()) std::snprintf(overlay, sizeof overlay, "frame %.1f ms", f.frame_ms.back());
  ImGui::PlotLines("##frames", f.frame_ms.data(), static_cast<int>(f.frame_ms.size()), 0, overlay, 0.0f, FLT_MAX,
                   ImVec2(ImGui::GetContentRegionAvail().x, 50));
  ImGui::Text("last step %.1f ms, its digest %.1f ms", f.step_ms, f.refresh_ms);
  ImGui::TextDisabled("frames above; present mode %s", f.present_mode);
}

void display_section(UiState& ui, UiActions& act) {
  DrawToggles& t = ui.draw;
  ImGui::Checkbox("fill", &t.fill);
  ImGui::SameLine();
  ImGui::BeginDisabled(!ui.wireframe_available);
  ImGui::Checkbox("wireframe", &t.wireframe);
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::Checkbox("segments", &t.segments);
  ImGui::SameLine();
  ImGui::Checkbox("candidates", &t.markers);
  ImGui::SetNextItemWidth(120);
  ImGui::SliderFloat("segment px", &t.segment_width_px, 1, 8, "%.1f");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(80);
  ImGui::SliderFloat("marker", &t.marker_size_px, 3, 20, "%.0f");
  if (ImGui::Button("Fit to view (F)")) act.fit = true;
}

void save_section(UiState& ui, const Session& s, UiActions& act) {
  ImGui::BeginDisabled(!s.loaded());
  ImGui::SetNextItemWidth(-90);
  ImGui::InputText("##base", &ui.save_base);
  ImGui::SameLine();
  if (ImGui::Button("Triangle", ImVec2(-1, 0))) act.save_triangle = true;
  // The CLI's output switches, as positive choices: -N/-E/-P clear .node/.ele/.poly.
  ImGui::Checkbox(".node", &ui.save.write_node);
  ImGui::SameLine();
  ImGui::Checkbox(".ele", &ui.save.write_ele);
  ImGui::SameLine();
  ImGui::Checkbox(".poly", &ui.save.write_poly);
  ImGui::Checkbox("-z", &ui.save.zero_based);
  ImGui::SameLine();
  ImGui::Checkbox("-e", &ui.save.write_edges);
  ImGui::SameLine();
  ImGui::Checkbox("-n", &ui.save.write_neigh);
  ImGui::SameLine();
  ImGui::Checkbox("-A", &ui.save.region_attributes);
  ImGui::SetNextItemWidth(-90);
  ImGui::InputText("##vtu", &ui.vtu_path);
  ImGui::SameLine();
  if (ImGui::Button("VTK .vtu", ImVec2(-1, 0))) act.save_vtu = true;
  if (ImGui::Button("Check the mesh (--check)", ImVec2(-1, 0))) act.check = true;
  ImGui::EndDisabled();
  ImGui::SetNextItemWidth(-90);
  ImGui::InputText("##png", &ui.screenshot_path);
  ImGui::SameLine();
  if (ImGui::Button("PNG shot", ImVec2(-1, 0))) act.screenshot = true;
}

}  // namespace

void draw_ui(UiState& ui, const Session& s, const MeshDigest& d, const FrameStats& f, const std::string& device,
             UiActions& act) {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(kPanelWidth, io.DisplaySize.y));
  ImGui::Begin("gdmr-viewer", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_MenuBar);
  if (ImGui::BeginMenuBar()) {
    if (ImGui::BeginMenu("Assets")) {
      for (const std::string& a : ui.assets)
        if (ImGui::MenuItem(std::filesystem::path(a).filename().c_str())) act.open = a;
      if (ui.assets.empty()) ImGui::TextDisabled("none found in GDMR_ASSETS_DIR");
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
      if (ImGui::MenuItem("Fit to view", "F")) act.fit = true;
      ImGui::MenuItem("Wireframe", "W", &ui.draw.wireframe, ui.wireframe_available);
      ImGui::MenuItem("Segments", nullptr, &ui.draw.segments);
      ImGui::MenuItem("Candidates", nullptr, &ui.draw.markers);
      ImGui::EndMenu();
    }
    ImGui::EndMenuBar();
  }
  ImGui::TextDisabled("%s", device.c_str());
  if (ImGui::CollapsingHeader("Input", ImGuiTreeNodeFlags_DefaultOpen)) file_section(ui, s, act);
  if (ImGui::CollapsingHeader("Refinement", ImGuiTreeNodeFlags_DefaultOpen)) controls_section(ui, s, act);
  if (ImGui::CollapsingHeader("Settings")) settings_section(ui, s);
  if (ImGui::CollapsingHeader("Mesh", ImGuiTreeNodeFlags_DefaultOpen)) mesh_section(s, d);
  if (ImGui::CollapsingHeader("Smallest angles", ImGuiTreeNodeFlags_DefaultOpen)) {
    legend_section(ui);
    histogram_section(d);
  }
  if (ImGui::CollapsingHeader("Timing", ImGuiTreeNodeFlags_DefaultOpen)) timing_section(ui, s, f);
  if (ImGui::CollapsingHeader("Display")) display_section(ui, act);
  if (ImGui::CollapsingHeader("Save")) save_section(ui, s, act);
  if (!ui.message.empty()) {
    ImGui::Separator();
    ImGui::PushStyleColor(ImGuiCol_Text, ui.message_is_error ? ImVec4(1, 0.45f, 0.4f, 1) : ImVec4(0.7f, 0.9f, 1, 1));
    ImGui::TextWrapped("%s", ui.message.c_str());
    ImGui::PopStyleColor();
  }
  ImGui::End();
}

std::vector<std::string> list_assets(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".poly") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace gdmr
