// The console's windows by id, with their titles and the names a script opens them by. A new
// window is a row here, a file under console/windows/ and a member of the Desk.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace magellan::console {

enum class WindowId : int { kWorld, kRoomGrid, kPlaces, kMatch, kNetwork, kTeach, kNavigate, kSimulation, kEvents };
inline constexpr int kWindowCount = 9;

struct WindowInfo {
  WindowId id;
  const char* title;  // as the View menu and the title bar show it
  const char* name;   // as a script names it (`open network`)
  bool needs_robot;   // meaningless when a database is only inspected
};

inline constexpr std::array<WindowInfo, kWindowCount> kWindows = {{
    {WindowId::kWorld, "World", "world", true},
    {WindowId::kRoomGrid, "Room grid", "room-grid", false},
    {WindowId::kPlaces, "Places", "places", false},
    {WindowId::kMatch, "Match", "match", true},
    {WindowId::kNetwork, "Network", "network", false},
    {WindowId::kTeach, "Teach", "teach", true},
    {WindowId::kNavigate, "Navigate", "navigate", true},
    {WindowId::kSimulation, "Simulation", "simulation", true},
    {WindowId::kEvents, "Events", "events", false},
}};

inline const WindowInfo& info(WindowId id) { return kWindows[static_cast<std::size_t>(id)]; }

inline std::optional<WindowId> window_named(std::string_view name) {
  for (const WindowInfo& w : kWindows)
    if (name == w.name) return w.id;
  return std::nullopt;
}

}  // namespace magellan::console
