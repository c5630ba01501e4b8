// Room grid: a room's evidence grid (the active room's unless another is chosen) in its own
// frame, the estimated and true poses, the short-term grids as they build up towards
// maturity, and the latest registration's correction, drawn ten times its size.
#include <imgui.h>

#include "console/format.hpp"
#include "console/windows/windows.hpp"

namespace magellan::console {

namespace {

constexpr ImU32 kShortTerm = IM_COL32(255, 150, 40, 230);
constexpr ImU32 kTruth = IM_COL32(70, 220, 110, 255);
constexpr ImU32 kEstimate = IM_COL32(255, 240, 80, 255);
constexpr ImU32 kCorrection = IM_COL32(255, 70, 200, 255);
constexpr double kCorrectionScale = 10.0;

controller::map::RoomId choose_room(const View& v, std::string& chosen) {
  const auto& map = v.map();
  const auto active = v.snapshot().active_room;
  const std::string active_name = active.valid() ? std::string(map.room(active).name.view()) : "";
  // Inspecting, there is no active room: the first one is shown until another is chosen.
  if (chosen.empty() && !active.valid() && map.room_count() > 0) chosen = map.room(controller::map::RoomId(0)).name.view();
  const std::string label = chosen.empty() ? (active.valid() ? "active: " + active_name : "none") : chosen;
  ImGui::SetNextItemWidth(200);
  if (ImGui::BeginCombo("room", label.c_str())) {
    if (!v.inspecting() && ImGui::Selectable("the active room", chosen.empty())) chosen.clear();
    for (const auto r : controller::map::rooms(map)) {
      const std::string name(map.room(r).name.view());
      if (ImGui::Selectable(name.c_str(), chosen == name)) chosen = name;
    }
    ImGui::EndCombo();
  }
  if (!chosen.empty()) return map.find_room(chosen);
  if (!active.valid() && map.room_count() > 0) return controller::map::RoomId(0);
  return active;
}

// Under the grid: each short-term grid's way to maturity, the registrations so far and the
// last one.
void localization_status(const View& v) {
  const auto& loc = v.controller.localizer();
  const auto& snap = v.snapshot();
  ImGui::TextUnformatted("short-term");
  const float gap = ImGui::GetStyle().ItemSpacing.x;
  ImGui::SameLine();
  const float width = (ImGui::GetContentRegionAvail().x - (loc.slot_count() - 1) * gap) / loc.slot_count();
  for (int i = 0; i < loc.slot_count(); ++i) {
    const auto s = loc.slot(i);
    if (i) ImGui::SameLine();
    const double done = s.live ? (snap.odometry.distance_m - s.start_distance_m) / loc.options().maturity_m : 0.0;
    const std::string label = !s.live       ? format("%d: unused", i + 1)
                              : s.registering ? format("%d: registering", i + 1)
                                              : format("%d: %.0f %% grown", i + 1, 100.0 * std::min(done, 1.0));
    ImGui::ProgressBar(static_cast<float>(std::min(done, 1.0)), {width, 0}, label.c_str());
  }
  ImGui::Text("registrations accepted %llu, rejected %llu; translation scale %.4f",
              static_cast<unsigned long long>(snap.registrations_accepted),
              static_cast<unsigned long long>(snap.registrations_rejected), snap.translation_scale);
  if (const auto& c = v.journal.registration()) {
    const double moved = (c->after.translation() - c->before.translation()).norm();
    ImGui::TextWrapped("last registration (tick %llu): %s, score %d, margin %d; correction %.1f in, %.2f deg",
                       static_cast<unsigned long long>(c->tick), to_string(c->registration.status),
                       c->registration.score, c->registration.margin, moved / 0.0254,
                       hal::rad_to_deg(hal::wrap_angle(c->after.theta - c->before.theta)));
  } else {
    ImGui::TextDisabled("no registration yet: drive the robot %.1f m in a mapped room", loc.options().maturity_m);
  }
}

}  // namespace

void RoomGridWindow::draw(bool* open, const View& v) {
  if (!ImGui::Begin("Room grid", open)) {
    ImGui::End();
    return;
  }
  const controller::map::RoomId id = choose_room(v, chosen);
  if (!id.valid()) {
    ImGui::TextDisabled("No room yet: teach a viewpoint or a place.");
    ImGui::End();
    return;
  }
  const auto& r = v.map().room(id);
  const bool active = id == v.snapshot().active_room && !v.inspecting();
  ImGui::SameLine();
  if (!r.mapped)
    ImGui::TextDisabled("not mapped yet: sweep a viewpoint");
  else if (r.viewpoints > 0)
    ImGui::Text("%d viewpoint%s swept here", r.viewpoints, r.viewpoints == 1 ? "" : "s");
  else
    ImGui::TextUnformatted("the stored grid");
  grid_legend();
  if (active) {
    ImGui::SameLine();
    swatch(kShortTerm, "short-term");
    ImGui::SameLine();
    swatch(kCorrection, "correction x10");
  }

  room.update(r.grid);
  const double res = r.grid.resolution();
  Bounds fit;
  fit.add({-0.5 * r.grid.width() * res, -0.5 * r.grid.height() * res});
  fit.add({0.5 * r.grid.width() * res, 0.5 * r.grid.height() * res});
  const float text_lines = active ? 4.4f : 0.5f;
  canvas.begin("room", fit, text_lines * ImGui::GetTextLineHeightWithSpacing());
  room.draw(canvas, {}, res);
  const auto& loc = v.controller.localizer();
  const auto& snap = v.snapshot();
  if (active) {
    short_term.resize(static_cast<std::size_t>(loc.slot_count()));
    for (int i = 0; i < loc.slot_count(); ++i) {
      const auto s = loc.slot(i);
      if (!s.live) continue;
      short_term[static_cast<std::size_t>(i)].update(loc.grid(i), GridStyle::kOverlay, kShortTerm);
      short_term[static_cast<std::size_t>(i)].draw(canvas, s.origin, res);
    }
    if (const auto& c = v.journal.correction()) {
      const hal::Vec2 from = c->before.translation();
      canvas.arrow(from, from + (c->after.translation() - from) * kCorrectionScale, kCorrection, 2.5f);
    }
    canvas.pose(snap.odometry.pose, v.controller.robot().base.radius_m, kEstimate, false);
  }
  if (v.sim)
    if (const hal::sim::Room* w = v.sim->world().find_room(r.name.view()))
      canvas.pose(w->frame.inverse() * v.sim->truth().pose, v.controller.robot().base.radius_m, kTruth, false);
  canvas.scale_bar();
  canvas.end();

  if (active) localization_status(v);
  ImGui::End();
}

}  // namespace magellan::console
