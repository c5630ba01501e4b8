// Network: the places at their poses and the directed links between them, each coloured and
// labelled by its confidence (red 0, yellow 0.5, green 1) and, once navigation has learned
// it, its successes and failures; the current plan drawn under its links in cyan, the link
// being driven brighter; pointing at a link shows its traversal counts and its confidence
// history as the database records it (link_events). Clicking a place selects it (ringed here
// and in World, enlarged in Places).
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "console/format.hpp"
#include "console/room_frames.hpp"
#include "console/windows/windows.hpp"

namespace magellan::console {

namespace {

namespace cm = controller::map;
constexpr ImU32 kPlace = IM_COL32(200, 120, 255, 255);
constexpr ImU32 kSelected = IM_COL32(255, 255, 255, 255);
constexpr ImU32 kPlan = IM_COL32(60, 200, 255, 150);
constexpr ImU32 kDriving = IM_COL32(120, 235, 255, 255);
constexpr double kSideOffset_m = 0.12;  // the two directions of a pair drawn apart

ImU32 confidence_colour(double c) {
  const float t = static_cast<float>(std::clamp(c, 0.0, 1.0));
  const float r = t < 0.5f ? 1.0f : 2.0f * (1.0f - t), g = t < 0.5f ? 2.0f * t : 1.0f;
  return IM_COL32(static_cast<int>(40 + 215 * r), static_cast<int>(40 + 200 * g), 50, 255);
}

struct DrawnLink {
  cm::LinkId id;
  hal::Vec2 a, b;  // as drawn, in the plane
};

double pixel_distance(const Canvas& c, const DrawnLink& l, ImVec2 m) {
  const ImVec2 a = c.to_screen(l.a), b = c.to_screen(l.b);
  const float dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  const float t = len2 > 0 ? std::clamp(((m.x - a.x) * dx + (m.y - a.y) * dy) / len2, 0.0f, 1.0f) : 0.0f;
  return std::hypot(m.x - (a.x + t * dx), m.y - (a.y + t * dy));
}

// Each link as an arrow from place to place, shifted to the right of travel so that the two
// directions of a pair lie side by side, and stopping short of the place markers.
std::vector<DrawnLink> lay_out(const cm::WorldMap& map, const std::vector<hal::Vec2>& at) {
  std::vector<DrawnLink> drawn;
  for (const auto id : cm::links(map)) {
    const cm::Link& l = map.link(id);
    const hal::Vec2 a = at[l.from.slot()], b = at[l.to.slot()], d = b - a;
    const double len = d.norm();
    if (len < 1e-6) continue;
    const hal::Vec2 side{d.y / len * kSideOffset_m, -d.x / len * kSideOffset_m};
    const hal::Vec2 u = d * (1.0 / len);
    const double r = std::min(0.25, 0.3 * len);
    drawn.push_back({id, a + side + u * r, b + side - u * r});
  }
  return drawn;
}

// The plan to highlight: the route of the navigation in progress, and the link it drives.
struct Plan {
  std::vector<cm::LinkId> links;
  cm::LinkId driving;
  bool has(cm::LinkId id) const { return std::find(links.begin(), links.end(), id) != links.end(); }
};

Plan current_plan(const View& v) {
  Plan p;
  const auto& nav = v.journal.navigation();
  if (!nav || !nav->running() || v.inspecting()) return p;
  p.links = nav->plan;
  if (v.snapshot().nav_phase == controller::core::NavPhase::kTraversing) p.driving = v.snapshot().nav_link;
  return p;
}

void draw_links(const Canvas& canvas, const cm::WorldMap& map, const std::vector<DrawnLink>& drawn,
                const DrawnLink* hover, const Plan& plan) {
  for (const DrawnLink& l : drawn)  // the plan first, under everything
    if (plan.has(l.id)) canvas.line(l.a, l.b, l.id == plan.driving ? kDriving : kPlan, l.id == plan.driving ? 12.0f : 9.0f);
  for (const DrawnLink& l : drawn) {
    const cm::Link& link = map.link(l.id);
    const double c = link.confidence;
    if (&l == hover) canvas.line(l.a, l.b, kSelected, 6.0f);
    canvas.arrow(l.a, l.b, confidence_colour(c), 1.5f + 2.5f * static_cast<float>(c), 10.0f);
    // The label on the right of travel, its middle as far out as its half size across the
    // arrow, so that it keeps clear of the arrow going the other way and of that one's label.
    const std::string label = link.successes + link.failures > 0
                                  ? format("%.2f (%d/%d)", c, link.successes, link.failures)
                                  : format("%.2f", c);
    const ImVec2 size = ImGui::CalcTextSize(label.c_str());
    const hal::Vec2 d = l.b - l.a;
    const float n = static_cast<float>(d.norm());
    const float nx = static_cast<float>(d.y) / n, ny = static_cast<float>(d.x) / n;  // right of travel, on screen
    const float out = 8.0f + std::abs(nx) * size.x * 0.5f + std::abs(ny) * size.y * 0.5f;
    const ImVec2 off{nx * out - size.x * 0.5f, ny * out - size.y * 0.5f};
    canvas.text((l.a + l.b) * 0.5, confidence_colour(c), label.c_str(), off);
  }
}

void legend() {
  ImGui::TextUnformatted("confidence");
  ImGui::SameLine();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float w = 120, h = ImGui::GetTextLineHeight();
  for (int i = 0; i < 24; ++i)
    ImGui::GetWindowDrawList()->AddRectFilled({p.x + i * w / 24, p.y}, {p.x + (i + 1) * w / 24, p.y + h},
                                              confidence_colour(i / 23.0));
  ImGui::Dummy({w, h});
  ImGui::SameLine();
  ImGui::TextUnformatted("0 .. 1  (successes/failures)");
}

void tooltip(const View& v, const cm::Link& l) {
  const auto& map = v.map();
  const std::string from(map.place(l.from).name.view()), to(map.place(l.to).name.view());
  ImGui::BeginTooltip();
  ImGui::Text("%s -> %s", from.c_str(), to.c_str());
  ImGui::Text("confidence %.3f, %d successes, %d failures", l.confidence, l.successes, l.failures);
  const auto& events = v.history.of(from, to);
  if (!v.history.error().empty()) {
    ImGui::TextDisabled("history unavailable: %s", v.history.error().c_str());
  } else if (events.empty()) {
    ImGui::TextDisabled("no traversals recorded in %s", v.status.db_path.c_str());
  } else {
    std::vector<float> after{static_cast<float>(events.front().before)};
    for (const auto& e : events) after.push_back(static_cast<float>(e.after));
    ImGui::PlotLines("##history", after.data(), static_cast<int>(after.size()), 0, "confidence", 0.0f, 1.0f, {260, 60});
    const std::size_t first = events.size() > 8 ? events.size() - 8 : 0;
    for (std::size_t i = first; i < events.size(); ++i)
      ImGui::Text("run %lld tick %lld: %s %.3f -> %.3f", static_cast<long long>(events[i].run_id),
                  static_cast<long long>(events[i].tick), to_string(events[i].outcome), events[i].before, events[i].after);
  }
  ImGui::EndTooltip();
}

}  // namespace

void NetworkWindow::draw(bool* open, const View& v, Shared& shared) {
  if (!ImGui::Begin("Network", open)) {
    ImGui::End();
    return;
  }
  const auto& map = v.map();
  ImGui::Text("%d places, %d links", map.place_count(), map.link_count());
  ImGui::SameLine();
  legend();
  const Plan plan = current_plan(v);
  if (!plan.links.empty()) {
    std::string route = "plan:";
    for (std::size_t i = 0; i < plan.links.size(); ++i) {
      if (!plan.links[i].valid() || plan.links[i].value >= map.link_count()) continue;
      const cm::Link& l = map.link(plan.links[i]);
      if (i == 0) route.append(" ").append(map.place(l.from).name.view());
      route.append(" -> ").append(map.place(l.to).name.view());
    }
    ImGui::TextColored({0.3f, 0.8f, 1.0f, 1.0f}, "%s", route.c_str());
  }
  const RoomFrames frames(map, v.sim ? &v.sim->world() : nullptr);
  Bounds fit;
  std::vector<hal::Vec2> at(static_cast<std::size_t>(map.place_count()));
  for (const auto p : cm::places(map)) {
    at[p.slot()] = frames.to_plane(map.place(p).room, map.place(p).pose_in_room).translation();
    fit.add(at[p.slot()]);
  }
  if (fit.empty() && v.sim)  // nothing taught yet: the building
    for (const hal::Segment& s : v.sim->world().walls) {
      fit.add(s.a);
      fit.add(s.b);
    }
  fit.pad(1.5);  // room for the names to the right of the places
  canvas.begin("network", fit);
  if (v.sim)  // the building, faintly, for orientation
    for (const hal::Segment& s : v.sim->world().walls) canvas.line(s.a, s.b, IM_COL32(120, 120, 130, 110), 1.0f);

  const std::vector<DrawnLink> drawn = lay_out(map, at);
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const DrawnLink* hover = nullptr;
  double best = 6.0;  // px
  if (canvas.hovered())
    for (const DrawnLink& l : drawn)
      if (const double dpx = pixel_distance(canvas, l, mouse); dpx < best) {
        best = dpx;
        hover = &l;
      }
  draw_links(canvas, map, drawn, hover, plan);
  std::string hovered_place;
  for (const auto p : cm::places(map)) {
    const std::string name(map.place(p).name.view());
    const bool selected = name == shared.selected_place;
    canvas.circle(at[p.slot()], 0.15, selected ? kSelected : kPlace, true);
    canvas.label(at[p.slot()], IM_COL32(235, 235, 235, 255), name.c_str(), {8, -18});
    const ImVec2 s = canvas.to_screen(at[p.slot()]);
    if (canvas.hovered() && std::hypot(mouse.x - s.x, mouse.y - s.y) < 9.0f) hovered_place = name;
  }
  if (!v.inspecting() && v.snapshot().active_room.valid())
    canvas.pose(frames.to_plane(v.snapshot().active_room, v.snapshot().odometry.pose),
                v.controller.robot().base.radius_m, IM_COL32(255, 240, 80, 255), false);
  canvas.scale_bar();
  canvas.end();
  if (!hovered_place.empty()) {
    ImGui::SetTooltip("%s (click to select)", hovered_place.c_str());
    if (canvas.clicked(ImGuiMouseButton_Left)) shared.selected_place = hovered_place == shared.selected_place ? "" : hovered_place;
  } else if (hover) {
    tooltip(v, map.link(hover->id));
  }
  if (map.place_count() == 0) ImGui::TextDisabled("No places yet.");
  ImGui::End();
}

}  // namespace magellan::console
