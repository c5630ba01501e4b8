// World: the simulated truth -- walls, furniture, doors, people, the robot where it is and
// where it believes it is, the latest sonar cones (those that came back over a specular path
// in orange) and laser rays. Drag to pan, wheel to zoom, double-click to fit, right-click to
// drive there or move the robot there.
#include <imgui.h>

#include <cmath>
#include <vector>

#include "console/format.hpp"
#include "console/room_frames.hpp"
#include "console/windows/windows.hpp"

namespace magellan::console {

namespace {

constexpr ImU32 kWall = IM_COL32(235, 235, 235, 255);
constexpr ImU32 kFurniture = IM_COL32(150, 110, 70, 200);
constexpr ImU32 kDoorClosed = IM_COL32(220, 60, 60, 255);
constexpr ImU32 kDoorOpen = IM_COL32(120, 200, 120, 160);
constexpr ImU32 kPerson = IM_COL32(250, 200, 60, 230);
constexpr ImU32 kSonar = IM_COL32(60, 190, 230, 40);
constexpr ImU32 kSonarEdge = IM_COL32(60, 190, 230, 140);
constexpr ImU32 kSpecular = IM_COL32(255, 130, 20, 60);
constexpr ImU32 kSpecularEdge = IM_COL32(255, 130, 20, 220);
constexpr ImU32 kLaser = IM_COL32(255, 60, 60, 200);
constexpr ImU32 kTruth = IM_COL32(70, 220, 110, 255);
constexpr ImU32 kEstimate = IM_COL32(255, 240, 80, 255);
constexpr ImU32 kPlace = IM_COL32(200, 120, 255, 255);

void legend_mark(ImU32 c, const char* label) {
  swatch(c | IM_COL32(0, 0, 0, 255), label);
  ImGui::SameLine();
}

// One cone: a wedge from the transducer out to the reading.
void cone(const Canvas& c, hal::Vec2 at, double bearing, double half, double range, ImU32 fill, ImU32 edge) {
  std::vector<hal::Vec2> pts{at};
  for (int i = 0; i <= 8; ++i) pts.push_back(at + hal::unit(bearing - half + i * half / 4.0) * range);
  c.fill(pts, fill);
  c.polygon(std::span(pts).subspan(1), edge, false, 1.0f);
}

void draw_sensors(const Canvas& c, const hal::sim::Simulator& sim, const hal::RobotConfig& robot) {
  const hal::SensorFrame& f = sim.read();
  const hal::sim::Truth& t = sim.truth();
  const hal::Vec2 centre = t.pose.translation();
  for (int i = 0; i < robot.sonar.count; ++i) {
    if (!(f.sonar_fresh & (1u << i))) continue;
    const double bearing = t.turret_rad + robot.sonar_angle(i);
    const hal::Vec2 at = centre + hal::unit(bearing) * robot.sonar.mount_radius_m;
    const bool specular = sim.sonar_specular() & (1u << i);
    const double range = f.sonar_range_m[static_cast<std::size_t>(i)];
    const bool none = range >= robot.sonar.max_range_m - 1e-3;
    cone(c, at, bearing, 0.5 * robot.sonar.cone_rad, range, none ? 0u : (specular ? kSpecular : kSonar),
         specular ? kSpecularEdge : (none ? IM_COL32(60, 190, 230, 50) : kSonarEdge));
  }
  const hal::Vec2 from = centre + hal::unit(t.turret_rad) * robot.laser.mount_offset_m;
  for (int k = 0; k < f.laser_count; ++k) {
    const double range = f.laser_range_m[static_cast<std::size_t>(k)];
    const bool none = range >= robot.laser.max_range_m - 1e-3;
    c.line(from, from + hal::unit(t.turret_rad + robot.laser_angle(k)) * range,
           none ? IM_COL32(255, 60, 60, 50) : kLaser, 1.0f);
  }
}

void draw_world(const Canvas& c, const hal::sim::World& w, const hal::sim::Simulator& sim) {
  for (const hal::sim::Room& r : w.rooms) c.polygon(r.outline, IM_COL32(80, 110, 160, 160), true, 1.0f);
  for (const hal::sim::Furniture& f : sim.world().furniture) {
    const auto k = f.corners();
    c.fill(k, kFurniture);
  }
  for (const hal::sim::Room& r : w.rooms) {  // over the furniture
    Bounds b;
    for (const hal::Vec2& p : r.outline) b.add(p);
    c.text({b.lo.x, b.hi.y}, IM_COL32(140, 170, 220, 255), r.name.c_str(), {4, 2});
  }
  for (const hal::Segment& s : w.walls) c.line(s.a, s.b, kWall, 2.0f);
  for (const hal::sim::Door& d : sim.world().doors)
    c.line(d.span.a, d.span.b, d.closed ? kDoorClosed : kDoorOpen, d.closed ? 4.0f : 1.5f);
  for (const hal::sim::PersonState& p : sim.people()) c.circle(p.position, p.radius_m, kPerson, true);
}

}  // namespace

void WorldWindow::draw(bool* open, const View& v, Operator& op, Shared& shared) {
  if (!ImGui::Begin("World", open) || !v.sim) {
    ImGui::End();
    return;
  }
  const hal::sim::Simulator& sim = *v.sim;
  const hal::RobotConfig& robot = v.controller.robot();
  legend_mark(kTruth, "robot (truth)");
  legend_mark(kEstimate, "its estimate");
  legend_mark(kPlace, "taught place");
  swatch(kPerson, "person");
  legend_mark(kSonarEdge, "sonar");
  legend_mark(kSpecularEdge, "sonar, specular echo");
  legend_mark(kLaser, "laser");
  swatch(kDoorClosed, "closed door");
  if (shared.picking_kidnap) ImGui::TextColored({1, 0.8f, 0.3f, 1}, "Kidnap: press where the robot goes, drag towards its heading (right button pans)");

  Bounds fit;
  for (const hal::Segment& s : sim.world().walls) {
    fit.add(s.a);
    fit.add(s.b);
  }
  fit.pad(0.5);
  canvas.begin("world", fit, 0.0f, shared.picking_kidnap ? ImGuiMouseButton_Right : ImGuiMouseButton_Left);
  draw_world(canvas, sim.world(), sim);
  draw_sensors(canvas, sim, robot);
  const RoomFrames frames(v.map(), &sim.world());
  for (const auto p : controller::map::places(v.map())) {
    const auto& place = v.map().place(p);
    const hal::Pose2 at = frames.to_plane(place.room, place.pose_in_room);
    const bool selected = shared.selected_place == place.name.view();
    canvas.circle(at.translation(), selected ? 0.18 : 0.12, kPlace, !selected, 2.0f);
    canvas.label(at.translation(), kPlace, std::string(place.name.view()).c_str());
  }
  canvas.pose(sim.truth().pose, robot.base.radius_m, kTruth, true);
  const auto room = v.snapshot().active_room;
  if (room.valid()) canvas.pose(frames.to_plane(room, v.snapshot().odometry.pose), robot.base.radius_m, kEstimate, false);
  canvas.scale_bar();

  if (shared.picking_kidnap) {
    if (canvas.hovered() && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) pick_from = canvas.mouse();
    if (pick_from) {
      const hal::Vec2 to = canvas.mouse(), d = to - *pick_from;
      canvas.arrow(*pick_from, to, kTruth, 2.0f);
      if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
        const double heading = d.norm() > 0.05 ? std::atan2(d.y, d.x) : sim.truth().pose.theta;
        op.kidnap({pick_from->x, pick_from->y, heading});
        pick_from.reset();
        shared.picking_kidnap = false;
      }
    }
  }
  canvas.end();
  if (const auto at = canvas.clicked(ImGuiMouseButton_Right); at && !shared.picking_kidnap) {
    menu_at = *at;
    ImGui::OpenPopup("world menu");
  }
  if (ImGui::BeginPopup("world menu")) {
    ImGui::TextDisabled("(%.2f, %.2f) m", menu_at.x, menu_at.y);
    if (ImGui::MenuItem("Drive here")) op.drive_to({menu_at.x, menu_at.y, 0.0}, false);
    if (ImGui::MenuItem("Kidnap the robot here")) op.kidnap({menu_at.x, menu_at.y, sim.truth().pose.theta});
    ImGui::EndPopup();
  }
  ImGui::End();
}

}  // namespace magellan::console
