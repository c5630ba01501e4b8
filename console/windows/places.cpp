// Places: every stored place grid as a thumbnail with its name and room, in teaching order;
// a click enlarges one (and rings it in the World and Network windows). A place grid is
// centred on the place with its x axis along the heading the robot had there (to the right).
#include <imgui.h>

#include <algorithm>

#include "console/format.hpp"
#include "console/windows/windows.hpp"

namespace magellan::console {

void PlacesWindow::draw(bool* open, const View& v, Shared& shared) {
  if (!ImGui::Begin("Places", open)) {
    ImGui::End();
    return;
  }
  const auto& map = v.map();
  if (generation != v.status.generation) {  // reloaded: slots may hold other places now
    thumbnails.clear();
    uploaded = 0;
    generation = v.status.generation;
  }
  thumbnails.resize(static_cast<std::size_t>(map.place_count()));
  for (; uploaded < map.place_count(); ++uploaded)  // place grids never change once taught
    thumbnails[static_cast<std::size_t>(uploaded)].update(map.place(controller::map::PlaceId(uploaded)).grid);
  if (map.place_count() == 0) {
    ImGui::TextDisabled("No places yet: drive the robot somewhere and teach one (Teach window).");
    ImGui::End();
    return;
  }
  ImGui::Text("%d places", map.place_count());
  ImGui::SameLine();
  grid_legend();
  ImGui::SameLine();
  ImGui::SetNextItemWidth(80);
  ImGui::SliderFloat("size", &size, 48.0f, 192.0f, "%.0f px");

  const controller::map::PlaceId selected = map.find_place(shared.selected_place);
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  if (selected.valid()) {
    const auto& p = map.place(selected);
    const float big = std::max(64.0f, std::min(avail.x * 0.5f, avail.y - 2.5f * ImGui::GetTextLineHeightWithSpacing()));
    ImGui::BeginGroup();
    thumbnails[selected.slot()].image(big);
    ImGui::Text("%s in %s", std::string(p.name.view()).c_str(), std::string(map.room(p.room).name.view()).c_str());
    ImGui::Text("(%.2f, %.2f) m, %.1f deg", p.pose_in_room.x, p.pose_in_room.y, hal::rad_to_deg(p.pose_in_room.theta));
    ImGui::EndGroup();
    ImGui::SameLine();
  }
  ImGui::BeginChild("thumbnails");
  const float cell = size + ImGui::GetStyle().ItemSpacing.x;
  const int per_row = std::max(1, static_cast<int>(ImGui::GetContentRegionAvail().x / cell));
  for (const auto id : controller::map::places(map)) {
    const auto& p = map.place(id);
    if (id.value % per_row != 0) ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::PushID(id.value);
    const bool is_selected = id == selected;
    if (is_selected) ImGui::PushStyleColor(ImGuiCol_Button, IM_COL32(200, 120, 255, 255));
    if (ImGui::ImageButton(thumbnails[id.slot()].id(), {size, size}, {0, 1}, {1, 0}, 2))
      shared.selected_place = is_selected ? "" : std::string(p.name.view());
    if (is_selected) ImGui::PopStyleColor();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s: click to %s", std::string(p.name.view()).c_str(), is_selected ? "close" : "enlarge");
    const std::string name(p.name.view()), room(map.room(p.room).name.view());
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + size + 4);
    ImGui::TextUnformatted(name.c_str());
    ImGui::TextDisabled("%s", room.c_str());
    ImGui::PopTextWrapPos();
    ImGui::PopID();
    ImGui::EndGroup();
  }
  ImGui::EndChild();
  ImGui::End();
}

}  // namespace magellan::console
