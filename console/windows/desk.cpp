#include <imgui.h>
#include <imgui_internal.h>  // FindWindowByName: another window's rectangle

#include "console/format.hpp"
#include "console/windows/windows.hpp"

namespace magellan::console {

namespace {

// Default places as fractions of the display below the menu bar: x, y, width, height. Three
// columns: the world and the network on the left, the grids in the middle, the forms
// (teaching, navigation, the simulation), the places and the log on the right.
constexpr float kLayout[kWindowCount][4] = {
    {0.00f, 0.00f, 0.36f, 0.53f},  // World
    {0.36f, 0.00f, 0.32f, 0.53f},  // Room grid
    {0.68f, 0.69f, 0.32f, 0.16f},  // Places
    {0.36f, 0.53f, 0.32f, 0.47f},  // Match
    {0.00f, 0.53f, 0.36f, 0.47f},  // Network
    {0.68f, 0.00f, 0.32f, 0.28f},  // Teach
    {0.68f, 0.28f, 0.32f, 0.25f},  // Navigate
    {0.68f, 0.53f, 0.32f, 0.16f},  // Simulation
    {0.68f, 0.85f, 0.32f, 0.15f},  // Events
};
// Inspecting a database: no World, Match, Teach, Navigate or Simulation; the network gets the left half.
constexpr float kInspectLayout[kWindowCount][4] = {
    {0, 0, 0, 0},
    {0.45f, 0.00f, 0.30f, 0.60f},  // Room grid
    {0.75f, 0.00f, 0.25f, 0.60f},  // Places
    {0, 0, 0, 0},
    {0.00f, 0.00f, 0.45f, 1.00f},  // Network
    {0, 0, 0, 0},
    {0, 0, 0, 0},
    {0, 0, 0, 0},
    {0.45f, 0.60f, 0.55f, 0.40f},  // Events
};

}  // namespace

void section(const char* title) {
  ImGui::Spacing();
  ImGui::TextColored({0.55f, 0.75f, 1.0f, 1.0f}, "%s", title);
  ImGui::Separator();
}

Desk::Desk(bool inspecting) : inspecting_(inspecting) {
  for (const WindowInfo& w : kWindows) open_[static_cast<std::size_t>(w.id)] = !(inspecting && w.needs_robot);
}

void Desk::show(std::optional<WindowId> w, bool open) {
  for (const WindowInfo& i : kWindows)
    if (!w || i.id == *w) open_[static_cast<std::size_t>(i.id)] = open && !(inspecting_ && i.needs_robot);
}

void Desk::place_next(WindowId w) const {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float top = ImGui::GetFrameHeight();  // the menu bar
  const float* r = (inspecting_ ? kInspectLayout : kLayout)[static_cast<int>(w)];
  const ImVec2 size{vp->WorkSize.x, vp->Size.y - top};
  ImGui::SetNextWindowPos({vp->Pos.x + r[0] * size.x, vp->Pos.y + top + r[1] * size.y}, ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize({r[2] * size.x, r[3] * size.y}, ImGuiCond_FirstUseEver);
}

void Desk::background_next(WindowId w) const {
  const std::size_t i = static_cast<std::size_t>(w);
  bool overlaps = !shown_[i];
  for (std::size_t j = 0; j < kWindowCount && !overlaps; ++j) {
    if (j == i || !shown_[j] || !open_[j]) continue;
    const ImVec4 &a = rects_[i], &b = rects_[j];
    overlaps = a.x < b.z - 1 && b.x < a.z - 1 && a.y < b.w - 1 && b.y < a.w - 1;
  }
  ImGui::SetNextWindowBgAlpha(overlaps ? 1.0f : 0.0f);
}

void Desk::remember_rect(WindowId w) {
  const std::size_t i = static_cast<std::size_t>(w);
  const ImGuiWindow* window = ImGui::FindWindowByName(info(w).title);
  shown_[i] = window && open_[i];
  if (window) rects_[i] = {window->Pos.x, window->Pos.y, window->Pos.x + window->Size.x, window->Pos.y + window->Size.y};
}

void Desk::menu_bar(const View& v, Operator& op) {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("View")) {
    for (const WindowInfo& w : kWindows) {
      const bool usable = !(inspecting_ && w.needs_robot);
      ImGui::MenuItem(w.title, nullptr, &open_[static_cast<std::size_t>(w.id)], usable);
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Open all")) show(std::nullopt, true);
    if (ImGui::MenuItem("Close all")) show(std::nullopt, false);
    ImGui::Separator();
    if (ImGui::MenuItem("Quit")) quit_ = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Run", !v.inspecting())) {
    const Rate r = v.status.rate;
    if (ImGui::MenuItem("Pause", "space", r == Rate::kPaused)) op.set_rate(Rate::kPaused);
    if (ImGui::MenuItem("Step one tick", ".")) op.step_once();
    if (ImGui::MenuItem("1x (real time)", "1", r == Rate::kRealTime)) op.set_rate(Rate::kRealTime);
    if (ImGui::MenuItem("10x", "2", r == Rate::kTenTimes)) op.set_rate(Rate::kTenTimes);
    if (ImGui::MenuItem("As fast as possible", "3", r == Rate::kMax)) op.set_rate(Rate::kMax);
    ImGui::EndMenu();
  }
  const std::string where = v.inspecting() ? "inspecting " + v.status.db_path + " (read only)"
                                           : v.status.world + "  |  " + v.status.db_path;
  ImGui::TextDisabled("|");
  ImGui::TextUnformatted(where.c_str());
  if (!v.inspecting()) {
    ImGui::TextDisabled("|");
    ImGui::Text("tick %llu  t = %.1f s  |  %s  %.0f ticks/s  |  frame %.1f ms",
                static_cast<unsigned long long>(v.status.ticks), static_cast<double>(v.sim->now_us()) * 1e-6,
                to_string(v.status.rate), v.status.ticks_per_second, v.status.frame_ms);
  }
  ImGui::EndMainMenuBar();
}

void Desk::draw(const View& v, Operator& op) {
  menu_bar(v, op);
  // Keys for the run rate, when no text field has the keyboard.
  if (!v.inspecting() && !ImGui::GetIO().WantTextInput) {
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space), false))
      op.set_rate(v.status.rate == Rate::kPaused ? Rate::kRealTime : Rate::kPaused);
    for (const auto& [c, r] : {std::pair{'1', Rate::kRealTime}, {'2', Rate::kTenTimes}, {'3', Rate::kMax}})
      if (ImGui::IsKeyPressed(c, false)) op.set_rate(r);
    if (ImGui::IsKeyPressed('.', true)) op.step_once();
  }
  const auto is_open = [&](WindowId w) {
    bool* o = &open_[static_cast<std::size_t>(w)];
    if (*o) {
      place_next(w);
      background_next(w);
    }
    return o;
  };
  if (bool* o = is_open(WindowId::kWorld); *o) world_.draw(o, v, op, shared_);
  if (bool* o = is_open(WindowId::kRoomGrid); *o) room_grid_.draw(o, v);
  if (bool* o = is_open(WindowId::kPlaces); *o) places_.draw(o, v, shared_);
  if (bool* o = is_open(WindowId::kMatch); *o) match_.draw(o, v, op);
  if (bool* o = is_open(WindowId::kNetwork); *o) network_.draw(o, v, shared_);
  if (bool* o = is_open(WindowId::kTeach); *o) teach_.draw(o, v, op);
  if (bool* o = is_open(WindowId::kNavigate); *o) navigate_.draw(o, v, op);
  if (bool* o = is_open(WindowId::kSimulation); *o) simulation_.draw(o, v, op, shared_);
  if (bool* o = is_open(WindowId::kEvents); *o) events_.draw(o, v);
  for (const WindowInfo& w : kWindows) remember_rect(w.id);
}

}  // namespace magellan::console
