// An evidence grid as an OpenGL texture, one texel per cell, and the colours every grid view
// and its legend share: occupied dark, free light (both shaded by how certain the cell is),
// unknown -- exactly at the prior, never sensed -- a blue grey, so that a weakly free cell is
// never mistaken for one nobody looked at.
#pragma once

#include <imgui.h>

#include <cstdint>
#include <vector>

#include "console/canvas.hpp"
#include "controller/grid/evidence_grid.hpp"

namespace magellan::console {

enum class GridStyle {
  kMap,      // every cell: occupied / free / unknown
  kOverlay,  // occupied cells in the tint, free cells faintly, unknown transparent
  kOccupied, // occupied cells in the tint, everything else transparent
};

inline constexpr ImU32 kOccupiedColour = IM_COL32(20, 20, 24, 255);
inline constexpr ImU32 kFreeColour = IM_COL32(236, 236, 228, 255);
inline constexpr ImU32 kUnknownColour = IM_COL32(92, 104, 124, 255);

class GridTexture {
 public:
  GridTexture() = default;
  ~GridTexture();
  GridTexture(GridTexture&& o) noexcept;
  GridTexture& operator=(GridTexture&& o) noexcept;
  GridTexture(const GridTexture&) = delete;
  GridTexture& operator=(const GridTexture&) = delete;

  // Uploads the grid's cells (allocating the texture on first use or a change of size).
  void update(const controller::grid::EvidenceGrid& g, GridStyle style = GridStyle::kMap,
              ImU32 tint = IM_COL32(255, 0, 200, 255));
  bool ready() const { return texture_ != 0; }
  ImTextureID id() const;
  // Draws the grid on a canvas with its centre and axes at `frame` (a pose in the canvas's
  // plane).
  void draw(const Canvas& c, const hal::Pose2& frame, double resolution_m, ImU32 tint = IM_COL32_WHITE) const;
  // The grid as a plain image of side px, for thumbnails.
  void image(float px) const;

 private:
  unsigned texture_ = 0;  // GLuint
  int width_ = 0, height_ = 0;
  // The cells an overlay draws anything in (all of a map): drawing only that rectangle spares
  // a software renderer the transparent rest.
  int x0_ = 0, y0_ = 0, x1_ = 0, y1_ = 0;
  std::vector<std::uint32_t> pixels_;
};

// One line of swatches: occupied, free, unknown.
void grid_legend();
// A swatch and its label, on the current line.
void swatch(ImU32 colour, const char* label);

}  // namespace magellan::console
