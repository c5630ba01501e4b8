// The console's windows. Each is a small struct holding only its own UI state (a canvas's pan
// and zoom, textures of the grids it shows, the fields of a form) with a draw function taking
// `bool* open`, the frame's View and the Operator; none changes the controller except through
// the Operator. The Desk owns them all, the menu bar, and which are open.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "console/canvas.hpp"
#include "console/grid_texture.hpp"
#include "console/operator.hpp"
#include "console/view.hpp"
#include "console/windows/window_list.hpp"

namespace magellan::console {

// A titled rule between the parts of a window.
void section(const char* title);

// UI state that more than one window reads.
struct Shared {
  bool picking_kidnap = false;  // the World window turns the next drag into a kidnap pose
  std::string selected_place;   // enlarged in Places, ringed in Network and World
};

struct WorldWindow {
  Canvas canvas;
  std::optional<hal::Vec2> pick_from;  // where a kidnap drag began
  hal::Vec2 menu_at;                   // where the context menu was opened
  void draw(bool* open, const View& v, Operator& op, Shared& shared);
};

struct RoomGridWindow {
  Canvas canvas;
  GridTexture room;
  std::vector<GridTexture> short_term;
  std::string chosen;  // the room shown; empty: the active room
  void draw(bool* open, const View& v);
};

struct PlacesWindow {
  std::vector<GridTexture> thumbnails;  // by place slot
  int uploaded = 0;                     // places whose thumbnails are up to date
  std::uint64_t generation = ~0ull;
  float size = 96.0f;
  void draw(bool* open, const View& v, Shared& shared);
};

struct MatchWindow {
  Canvas canvas;
  GridTexture place, recognition;
  std::uint64_t shown = ~0ull;  // tick of the recognition the textures hold
  bool apply = true;
  void draw(bool* open, const View& v, Operator& op);
};

struct NetworkWindow {
  Canvas canvas;
  void draw(bool* open, const View& v, Shared& shared);
};

struct TeachWindow {
  std::string place, room, link_from, link_to, delete_place, delete_link;
  float confidence = 0.5f, step_m = 0.5f, turn_deg = 15.0f;
  bool tell_pose = true, both_ways = true;
  std::uint32_t last = 0;  // the last teaching command, whose outcome the window shows
  void draw(bool* open, const View& v, Operator& op);
};

struct NavigateWindow {
  std::string destination;
  std::uint32_t last = 0;  // the last navigation command, whose outcome the window shows
  void draw(bool* open, const View& v, Operator& op);
};

struct SimulationWindow {
  float kidnap[3] = {0, 0, 0};  // x m, y m, heading deg
  std::string layout;
  void draw(bool* open, const View& v, Operator& op, Shared& shared);
};

struct EventsWindow {
  bool info = true, warnings = true, errors = true, follow = true;
  std::uint64_t seen = 0;  // entries shown so far (to scroll to new ones)
  std::vector<std::size_t> shown;  // the entries the filters let through, this frame
  void draw(bool* open, const View& v);
};

class Desk {
 public:
  // inspecting: the windows that need a robot stay closed and greyed out.
  explicit Desk(bool inspecting);

  // The menu bar and every open window, laid out for the display when first shown.
  void draw(const View& v, Operator& op);
  void show(std::optional<WindowId> w, bool open);  // no window: all of them
  void select_place(const std::string& name) { shared_.selected_place = name; }
  bool quit_requested() const { return quit_; }
  void request_quit() { quit_ = true; }

 private:
  void menu_bar(const View& v, Operator& op);
  void place_next(WindowId w) const;
  // A window that overlaps no other draws no background of its own: the framebuffer is
  // cleared to the same colour, and a software renderer (Mesa's llvmpipe under Xvfb) pays for
  // every pixel filled, so the default tiled layout costs a fill of the screen less.
  void background_next(WindowId w) const;
  void remember_rect(WindowId w);

  bool inspecting_;
  std::array<bool, kWindowCount> open_{};
  std::array<ImVec4, kWindowCount> rects_{};  // each window's last rectangle: x0, y0, x1, y1
  std::array<bool, kWindowCount> shown_{};    // ... drawn in the last frame
  bool quit_ = false;
  Shared shared_;
  WorldWindow world_;
  RoomGridWindow room_grid_;
  PlacesWindow places_;
  MatchWindow match_;
  NetworkWindow network_;
  TeachWindow teach_;
  NavigateWindow navigate_;
  SimulationWindow simulation_;
  EventsWindow events_;
};

}  // namespace magellan::console
