// Teach: drive the robot (buttons, or the arrow keys / WASD when no text field has the
// keyboard), sweep a place or a room viewpoint where it stands -- each writes to the database
// when the controller reports it -- link two places, and delete a place or a link. The
// controller has no command to forget anything: a deletion is written to the database and the
// controller reloads the map from it.
#include <GLFW/glfw3.h>  // key codes, for WASD (Dear ImGui 1.86 names only a few letters)
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>

#include "console/format.hpp"
#include "console/windows/windows.hpp"

namespace magellan::console {

namespace {

namespace cm = controller::map;
namespace cc = controller::core;

const char* activity(const cc::Snapshot& s) {
  if (s.activity == cc::Activity::kSweeping) return "sweeping";
  if (s.activity == cc::Activity::kRecognizing) return "recognizing";
  if (s.motion != controller::motion::MotionMode::kIdle) return "driving";
  return "idle";
}

// A combo over the map's places; returns true when the choice changed.
void place_combo(const char* label, const cm::WorldMap& map, std::string& choice) {
  ImGui::SetNextItemWidth(150);
  if (!ImGui::BeginCombo(label, choice.empty() ? "(place)" : choice.c_str())) return;
  for (const auto p : cm::places(map)) {
    const std::string name(map.place(p).name.view());
    if (ImGui::Selectable(name.c_str(), name == choice)) choice = name;
  }
  ImGui::EndCombo();
}

void room_combo(const View& v, std::string& room) {
  std::vector<std::string> names;
  if (v.sim)
    for (const auto& r : v.sim->world().rooms) names.push_back(r.name);
  for (const auto r : cm::rooms(v.map()))
    if (std::find(names.begin(), names.end(), v.map().room(r).name.view()) == names.end())
      names.emplace_back(v.map().room(r).name.view());
  ImGui::SetNextItemWidth(130);
  if (!ImGui::BeginCombo("room", room.c_str())) return;
  for (const std::string& n : names)
    if (ImGui::Selectable(n.c_str(), n == room)) room = n;
  ImGui::EndCombo();
}

void drive(TeachWindow& w, const View& v, Operator& op) {
  const bool keys = !ImGui::GetIO().WantTextInput;
  const auto key = [&](int a, int b) { return keys && (ImGui::IsKeyPressed(a) || ImGui::IsKeyPressed(b)); };
  const double step = w.step_m, turn = hal::deg_to_rad(w.turn_deg);
  if (ImGui::ArrowButton("forward", ImGuiDir_Up) || key(ImGui::GetKeyIndex(ImGuiKey_UpArrow), GLFW_KEY_W)) op.drive_by(step, 0);
  ImGui::SameLine();
  if (ImGui::ArrowButton("back", ImGuiDir_Down) || key(ImGui::GetKeyIndex(ImGuiKey_DownArrow), GLFW_KEY_S)) op.drive_by(-step, 0);
  ImGui::SameLine();
  if (ImGui::ArrowButton("left", ImGuiDir_Left) || key(ImGui::GetKeyIndex(ImGuiKey_LeftArrow), GLFW_KEY_A)) op.drive_by(0, turn);
  ImGui::SameLine();
  if (ImGui::ArrowButton("right", ImGuiDir_Right) || key(ImGui::GetKeyIndex(ImGuiKey_RightArrow), GLFW_KEY_D)) op.drive_by(0, -turn);
  ImGui::SameLine();
  if (ImGui::Button("Stop")) op.stop();
  ImGui::SameLine();
  ImGui::SetNextItemWidth(70);
  ImGui::DragFloat("m", &w.step_m, 0.05f, 0.1f, 3.0f, "%.2f");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(60);
  ImGui::DragFloat("deg", &w.turn_deg, 1.0f, 1.0f, 180.0f, "%.0f");
  (void)v;
}

void status(const TeachWindow& w, const View& v) {
  const cc::Snapshot& s = v.snapshot();
  ImGui::Text("robot: %s", activity(s));
  if (s.activity == cc::Activity::kSweeping) {
    ImGui::SameLine();
    ImGui::ProgressBar(static_cast<float>(s.sweep_sets_taken) / std::max(1, s.sweep_sets_total), {-1, 0},
                       format("sweep set %d of %d", s.sweep_sets_taken, s.sweep_sets_total).c_str());
  }
  if (w.last == 0) return;
  const CommandState st = v.commands.state(w.last);
  const char* text = st == CommandState::kPending ? "in progress" : st == CommandState::kDone ? "done" : "failed";
  ImGui::SameLine();
  ImGui::TextDisabled("| last: %s %s", text, v.commands.outcome(w.last).c_str());
}

}  // namespace

void TeachWindow::draw(bool* open, const View& v, Operator& op) {
  if (!ImGui::Begin("Teach", open)) {
    ImGui::End();
    return;
  }
  const auto& map = v.map();
  status(*this, v);
  drive(*this, v, op);
  section("Teach here");
  if (place.empty()) place = format("place_%d", map.place_count() + 1);
  if (room.empty() && v.sim)
    if (const auto* r = v.sim->world().room_at(v.sim->truth().pose.translation())) room = r->name;
  ImGui::SetNextItemWidth(150);
  ImGui::InputText("name", &place);
  ImGui::SameLine();
  room_combo(v, room);
  ImGui::Checkbox("tell the true pose first (the operator measured it)", &tell_pose);
  if (ImGui::Button("Teach place here")) last = op.teach_place(place, room, tell_pose);
  ImGui::SameLine();
  if (ImGui::Button("Add room viewpoint")) last = op.add_viewpoint(room, tell_pose);

  section("Link two places");
  place_combo("from", map, link_from);
  ImGui::SameLine();
  place_combo("to", map, link_to);
  ImGui::SetNextItemWidth(120);
  ImGui::SliderFloat("confidence", &confidence, 0.05f, 1.0f, "%.2f");
  ImGui::SameLine();
  ImGui::Checkbox("both ways", &both_ways);
  ImGui::SameLine();
  if (ImGui::Button("Link")) last = op.link(link_from, link_to, confidence, both_ways);

  section("Delete (from the database; the controller reloads it)");
  place_combo("##delete place", map, delete_place);
  ImGui::SameLine();
  if (ImGui::Button("Delete place") && op.delete_place(delete_place)) delete_place.clear();
  ImGui::SetNextItemWidth(150);
  if (ImGui::BeginCombo("##delete link", delete_link.empty() ? "(link)" : delete_link.c_str())) {
    for (const auto id : cm::links(map)) {
      const cm::Link& l = map.link(id);
      const std::string name = std::string(map.place(l.from).name.view()) + " -> " + std::string(map.place(l.to).name.view());
      if (ImGui::Selectable(name.c_str(), name == delete_link)) delete_link = name;
    }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  if (ImGui::Button("Delete link") && !delete_link.empty()) {
    const auto arrow = delete_link.find(" -> ");
    if (op.delete_link(delete_link.substr(0, arrow), delete_link.substr(arrow + 4))) delete_link.clear();
  }
  ImGui::End();
}

}  // namespace magellan::console
