// Simulation: the operator's hands on the simulated world -- kidnap the robot (to a typed pose
// or one picked on the World window) without telling it, open and close doors, move the
// furniture to one of the world's layouts, switch the people off -- and how far the robot's
// belief is from the truth.
#include <imgui.h>

#include <cmath>

#include "console/format.hpp"
#include "console/room_frames.hpp"
#include "console/windows/windows.hpp"

namespace magellan::console {

void SimulationWindow::draw(bool* open, const View& v, Operator& op, Shared& shared) {
  if (!ImGui::Begin("Simulation", open) || !v.sim) {
    ImGui::End();
    return;
  }
  const hal::sim::Simulator& sim = *v.sim;
  const hal::Pose2 t = sim.truth().pose;
  ImGui::Text("truth (%.2f, %.2f) m %.1f deg", t.x, t.y, hal::rad_to_deg(t.theta));
  if (const auto room = v.snapshot().active_room; room.valid()) {
    const hal::Pose2 est = RoomFrames(v.map(), &sim.world()).to_plane(room, v.snapshot().odometry.pose);
    const hal::Pose2 e = t.inverse() * est;
    ImGui::SameLine();
    ImGui::Text("| estimate off by %.1f in, %.2f deg", std::hypot(e.x, e.y) / 0.0254,
                hal::rad_to_deg(std::abs(hal::wrap_angle(e.theta))));
  }
  ImGui::SetNextItemWidth(200);
  ImGui::InputFloat3("x m, y m, deg", kidnap, "%.2f");
  ImGui::SameLine();
  if (ImGui::Button("Kidnap")) op.kidnap({kidnap[0], kidnap[1], hal::deg_to_rad(kidnap[2])});
  if (ImGui::Button(shared.picking_kidnap ? "Picking... (cancel)" : "Pick on the World window"))
    shared.picking_kidnap = !shared.picking_kidnap;
  ImGui::SameLine();
  if (ImGui::Button("Here")) {
    kidnap[0] = static_cast<float>(t.x);
    kidnap[1] = static_cast<float>(t.y);
    kidnap[2] = static_cast<float>(hal::rad_to_deg(t.theta));
  }
  ImGui::SameLine();
  bool people = !sim.people().empty() || sim.world().people.empty();
  if (ImGui::Checkbox("people", &people)) op.set_people(people);

  if (!sim.world().doors.empty()) {
    ImGui::TextUnformatted("doors closed:");
    for (const hal::sim::Door& d : sim.world().doors) {
      ImGui::SameLine();
      bool closed = d.closed;
      if (ImGui::Checkbox(d.name.c_str(), &closed)) op.set_door(d.name, closed);
    }
  }
  if (!sim.world().layouts.empty()) {
    ImGui::SetNextItemWidth(160);
    if (ImGui::BeginCombo("layout", layout.empty() ? "as built" : layout.c_str())) {
      if (ImGui::Selectable("as built", layout.empty())) layout.clear();
      for (const hal::sim::Layout& l : sim.world().layouts)
        if (ImGui::Selectable(l.name.c_str(), l.name == layout)) layout = l.name;
      ImGui::EndCombo();
    }
    ImGui::SameLine();
    if (ImGui::Button("Apply")) op.apply_layout(layout);
  }
  const hal::sim::SimStats& st = sim.stats();
  ImGui::TextDisabled("%.1f m driven; sonar %llu readings, %llu specular", st.distance_m,
                      static_cast<unsigned long long>(st.sonar_readings),
                      static_cast<unsigned long long>(st.specular_readings));
  ImGui::End();
}

}  // namespace magellan::console
