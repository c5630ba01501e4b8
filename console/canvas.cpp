#include "console/canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace magellan::console {

void Bounds::add(hal::Vec2 p) {
  lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
  hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
}

void Bounds::pad(double m) {
  if (empty()) return;
  lo = lo - hal::Vec2{m, m};
  hi = hi + hal::Vec2{m, m};
}

void Canvas::fit_to(const Bounds& b) {
  if (b.empty() || size_.x < 2 || size_.y < 2) return;
  centre_ = (b.lo + b.hi) * 0.5;
  const double w = std::max(b.hi.x - b.lo.x, 0.5), h = std::max(b.hi.y - b.lo.y, 0.5);
  scale_ = std::min(size_.x / w, size_.y / h);
}

void Canvas::begin(const char* id, const Bounds& fit, float reserve_bottom, ImGuiMouseButton pan_button) {
  origin_ = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  size_ = {std::max(avail.x, 50.0f), std::max(avail.y - reserve_bottom, 50.0f)};
  ImGui::InvisibleButton(id, size_, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                                        ImGuiButtonFlags_MouseButtonMiddle);
  hovered_ = ImGui::IsItemHovered();
  const ImGuiIO& io = ImGui::GetIO();
  if (!moved_) fit_to(fit);
  if (hovered_ && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
    moved_ = false;
    fit_to(fit);
  }
  if (ImGui::IsItemActive() && ImGui::IsMouseDragging(pan_button)) {
    centre_ = centre_ - hal::Vec2{io.MouseDelta.x / scale_, -io.MouseDelta.y / scale_};
    moved_ = true;
  }
  if (ImGui::IsItemActivated()) dragged_ = false;
  if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Left) ||
                                ImGui::IsMouseDragging(ImGuiMouseButton_Right)))
    dragged_ = true;
  if (hovered_ && io.MouseWheel != 0.0f) {
    const hal::Vec2 at = mouse();
    scale_ = std::clamp(scale_ * std::pow(1.15, io.MouseWheel), 2.0, 5000.0);
    centre_ = centre_ + (at - mouse());  // keep the point under the pointer
    moved_ = true;
  }
  list_ = ImGui::GetWindowDrawList();
  // No background of its own: the window's is there already, and every pixel filled twice
  // costs a software renderer (Xvfb) dearly.
  list_->PushClipRect(origin_, {origin_.x + size_.x, origin_.y + size_.y}, true);
}

void Canvas::end() {
  list_->AddRect(origin_, {origin_.x + size_.x, origin_.y + size_.y}, IM_COL32(90, 90, 100, 255));
  list_->PopClipRect();
}

ImVec2 Canvas::to_screen(hal::Vec2 p) const {
  return {static_cast<float>(origin_.x + 0.5 * size_.x + (p.x - centre_.x) * scale_),
          static_cast<float>(origin_.y + 0.5 * size_.y - (p.y - centre_.y) * scale_)};
}

hal::Vec2 Canvas::to_world(ImVec2 s) const {
  return {centre_.x + (s.x - origin_.x - 0.5 * size_.x) / scale_,
          centre_.y - (s.y - origin_.y - 0.5 * size_.y) / scale_};
}

std::optional<hal::Vec2> Canvas::clicked(ImGuiMouseButton button) const {
  if (!hovered_ || dragged_ || !ImGui::IsMouseReleased(button)) return std::nullopt;
  return mouse();
}

void Canvas::line(hal::Vec2 a, hal::Vec2 b, ImU32 c, float px) const {
  list_->AddLine(to_screen(a), to_screen(b), c, px);
}

void Canvas::polygon(std::span<const hal::Vec2> pts, ImU32 c, bool closed, float px) const {
  std::vector<ImVec2> s;
  s.reserve(pts.size());
  for (const hal::Vec2& p : pts) s.push_back(to_screen(p));
  list_->AddPolyline(s.data(), static_cast<int>(s.size()), c, closed ? ImDrawFlags_Closed : 0, px);
}

void Canvas::fill(std::span<const hal::Vec2> pts, ImU32 c) const {
  std::vector<ImVec2> s;
  s.reserve(pts.size());
  for (const hal::Vec2& p : pts) s.push_back(to_screen(p));
  list_->AddConvexPolyFilled(s.data(), static_cast<int>(s.size()), c);
}

void Canvas::circle(hal::Vec2 c, double r, ImU32 colour, bool filled, float px) const {
  const float rp = std::max(2.0f, static_cast<float>(r * scale_));
  if (filled)
    list_->AddCircleFilled(to_screen(c), rp, colour, 24);
  else
    list_->AddCircle(to_screen(c), rp, colour, 24, px);
}

void Canvas::arrow(hal::Vec2 a, hal::Vec2 b, ImU32 c, float px, float head_px) const {
  const ImVec2 sa = to_screen(a), sb = to_screen(b);
  list_->AddLine(sa, sb, c, px);
  const float dx = sb.x - sa.x, dy = sb.y - sa.y, len = std::sqrt(dx * dx + dy * dy);
  if (len < 1.0f) return;
  const float ux = dx / len, uy = dy / len;
  const ImVec2 l{sb.x - head_px * ux + 0.5f * head_px * uy, sb.y - head_px * uy - 0.5f * head_px * ux};
  const ImVec2 r{sb.x - head_px * ux - 0.5f * head_px * uy, sb.y - head_px * uy + 0.5f * head_px * ux};
  list_->AddTriangleFilled(sb, l, r, c);
}

void Canvas::pose(const hal::Pose2& p, double radius_m, ImU32 c, bool filled) const {
  circle(p.translation(), radius_m, c, filled, 2.0f);
  const hal::Vec2 tip = p.translation() + hal::unit(p.theta) * (radius_m * 1.6);
  list_->AddLine(to_screen(p.translation()), to_screen(tip), filled ? IM_COL32(20, 20, 20, 255) : c, 2.0f);
  if (filled) list_->AddLine(to_screen(p.translation() + hal::unit(p.theta) * radius_m), to_screen(tip), c, 2.0f);
}

void Canvas::text(hal::Vec2 at, ImU32 c, const char* s, ImVec2 off) const {
  const ImVec2 p = to_screen(at);
  list_->AddText({p.x + off.x, p.y + off.y}, c, s);
}

void Canvas::label(hal::Vec2 at, ImU32 c, const char* s, ImVec2 off) const {
  const ImVec2 p = to_screen(at), size = ImGui::CalcTextSize(s);
  const ImVec2 a{p.x + off.x, p.y + off.y};
  list_->AddRectFilled({a.x - 2, a.y - 1}, {a.x + size.x + 2, a.y + size.y + 1}, IM_COL32(0, 0, 0, 170), 2.0f);
  list_->AddText(a, c, s);
}

void Canvas::image(ImTextureID tex, const hal::Vec2 (&k)[4], ImVec2 uv0, ImVec2 uv1, ImU32 tint) const {
  list_->AddImageQuad(tex, to_screen(k[0]), to_screen(k[1]), to_screen(k[2]), to_screen(k[3]), uv0, {uv1.x, uv0.y},
                      uv1, {uv0.x, uv1.y}, tint);
}

void Canvas::scale_bar() const {
  // The longest of 0.1, 0.2, 0.5, 1, 2, 5 ... m that is at most 120 px.
  double m = 0.1;
  for (double step : {0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0})
    if (step * scale_ <= 120.0) m = step;
  const float px = static_cast<float>(m * scale_);
  const ImVec2 a{origin_.x + 10, origin_.y + size_.y - 12};
  // On a dark plate: the bar often lies over a light grid.
  list_->AddRectFilled({a.x - 6, a.y - 12}, {a.x + px + 50, a.y + 6}, IM_COL32(0, 0, 0, 150), 3.0f);
  list_->AddLine(a, {a.x + px, a.y}, IM_COL32(230, 230, 230, 255), 2.0f);
  list_->AddLine({a.x, a.y - 4}, {a.x, a.y + 1}, IM_COL32(230, 230, 230, 255), 2.0f);
  list_->AddLine({a.x + px, a.y - 4}, {a.x + px, a.y + 1}, IM_COL32(230, 230, 230, 255), 2.0f);
  char buf[32];
  std::snprintf(buf, sizeof buf, m < 1.0 ? "%.1f m" : "%.0f m", m);
  list_->AddText({a.x + px + 6, a.y - 8}, IM_COL32(230, 230, 230, 255), buf);
}

}  // namespace magellan::console
