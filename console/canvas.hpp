// A 2-D view of a plane in metres (x right, y up, as in the world and room frames) filling a
// region of a window: fitted to the bounds it is given until the operator pans (drag with any
// mouse button) or zooms (wheel, about the pointer); a double-click fits again. Drawing goes
// through ImGui's draw list, clipped to the region.
#pragma once

#include <imgui.h>

#include <limits>
#include <optional>
#include <span>

#include "hal/geometry.hpp"

namespace magellan::console {

struct Bounds {
  hal::Vec2 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  hal::Vec2 hi{std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest()};
  void add(hal::Vec2 p);
  void pad(double m);
  bool empty() const { return lo.x > hi.x; }
};

class Canvas {
 public:
  // Lays out the region (the rest of the window, less reserve_bottom pixels) and takes the
  // mouse. pan_button: the button that pans (another may be kept for picking).
  void begin(const char* id, const Bounds& fit, float reserve_bottom = 0.0f,
             ImGuiMouseButton pan_button = ImGuiMouseButton_Left);
  void end();

  ImVec2 to_screen(hal::Vec2 p) const;
  hal::Vec2 to_world(ImVec2 s) const;
  float pixels_per_metre() const { return static_cast<float>(scale_); }
  ImDrawList* list() const { return list_; }
  bool hovered() const { return hovered_; }
  hal::Vec2 mouse() const { return to_world(ImGui::GetIO().MousePos); }
  // A click of the button without a drag, this frame: where, in metres.
  std::optional<hal::Vec2> clicked(ImGuiMouseButton button) const;
  ImVec2 top_left() const { return origin_; }
  ImVec2 size() const { return size_; }

  // Drawing in metres.
  void line(hal::Vec2 a, hal::Vec2 b, ImU32 colour, float px = 1.0f) const;
  void polygon(std::span<const hal::Vec2> points, ImU32 colour, bool closed, float px = 1.0f) const;
  void fill(std::span<const hal::Vec2> convex, ImU32 colour) const;
  void circle(hal::Vec2 c, double radius_m, ImU32 colour, bool filled, float px = 1.0f) const;
  // An arrow from a to b with a head of head_px pixels.
  void arrow(hal::Vec2 a, hal::Vec2 b, ImU32 colour, float px = 1.5f, float head_px = 8.0f) const;
  // A pose: a disc of radius_m with a line along its heading.
  void pose(const hal::Pose2& p, double radius_m, ImU32 colour, bool filled) const;
  void text(hal::Vec2 at, ImU32 colour, const char* s, ImVec2 offset_px = {4, -6}) const;
  // Text on a dark plate, readable over lines and grids.
  void label(hal::Vec2 at, ImU32 colour, const char* s, ImVec2 offset_px = {4, -6}) const;
  // A rectangle of a texture, uv0 to uv1, with its four corners at points of the plane (uv0
  // at corners[0], then (uv1.x, uv0.y), uv1, (uv0.x, uv1.y)): a grid turned and scaled by its
  // frame.
  void image(ImTextureID texture, const hal::Vec2 (&corners)[4], ImVec2 uv0, ImVec2 uv1,
             ImU32 tint = IM_COL32_WHITE) const;
  // A scale bar in the bottom left corner.
  void scale_bar() const;

 private:
  void fit_to(const Bounds& b);

  ImDrawList* list_ = nullptr;
  ImVec2 origin_{}, size_{};
  hal::Vec2 centre_;     // metres at the middle of the region
  double scale_ = 50.0;  // pixels per metre
  bool moved_ = false;  // panned or zoomed: until then the view follows `fit`
  bool hovered_ = false;
  bool dragged_ = false;  // the button went down here and moved: not a click
};

}  // namespace magellan::console
