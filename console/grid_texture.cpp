#include "console/grid_texture.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <cstdlib>
#include <utility>

namespace magellan::console {

namespace cg = controller::grid;

namespace {

// Mixes a and b, t in [0, 1] (channel by channel, alpha too).
ImU32 mix(ImU32 a, ImU32 b, float t) {
  ImU32 out = 0;
  for (int shift = 0; shift < 32; shift += 8) {
    const float ca = static_cast<float>((a >> shift) & 0xFF), cb = static_cast<float>((b >> shift) & 0xFF);
    out |= static_cast<ImU32>(ca + (cb - ca) * t + 0.5f) << shift;
  }
  return out;
}

// How sure a cell is, 0 (at the prior) to 1 (at the clamp), so shades show weak evidence too.
float certainty(int log_odds, int prior, int bound) {
  const int span = std::max(1, std::abs(bound - prior));
  return std::clamp(0.35f + 0.65f * static_cast<float>(std::abs(log_odds - prior)) / span, 0.0f, 1.0f);
}

ImU32 cell_colour(const cg::EvidenceGrid& g, int v, GridStyle style, ImU32 tint) {
  const cg::EvidenceGridOptions& o = g.options();
  switch (g.state_of(v)) {
    case cg::CellState::kOccupied:
      return style == GridStyle::kMap ? mix(IM_COL32(120, 120, 120, 255), kOccupiedColour, certainty(v, o.prior_log_odds, o.max_log_odds))
                                      : tint;
    case cg::CellState::kFree:
      if (style == GridStyle::kMap)
        return mix(IM_COL32(170, 172, 170, 255), kFreeColour, certainty(v, o.prior_log_odds, o.min_log_odds));
      return style == GridStyle::kOverlay ? (tint & 0x00FFFFFFu) | IM_COL32(0, 0, 0, 40) : 0u;
    case cg::CellState::kUnknown:
      return style == GridStyle::kMap ? kUnknownColour : 0u;
  }
  return 0u;
}

}  // namespace

GridTexture::~GridTexture() {
  if (texture_) {
    const GLuint t = texture_;
    glDeleteTextures(1, &t);
  }
}

GridTexture::GridTexture(GridTexture&& o) noexcept
    : texture_(std::exchange(o.texture_, 0)), width_(o.width_), height_(o.height_), pixels_(std::move(o.pixels_)) {}

GridTexture& GridTexture::operator=(GridTexture&& o) noexcept {
  std::swap(texture_, o.texture_);
  std::swap(width_, o.width_);
  std::swap(height_, o.height_);
  std::swap(pixels_, o.pixels_);
  return *this;
}

ImTextureID GridTexture::id() const {
  return reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(texture_));
}

void GridTexture::update(const cg::EvidenceGrid& g, GridStyle style, ImU32 tint) {
  const int w = g.width(), h = g.height();
  pixels_.resize(static_cast<std::size_t>(w) * h);
  const std::int16_t* cells = g.data();
  // ImU32 from IM_COL32 is laid out R, G, B, A in memory on a little-endian machine: GL_RGBA.
  x0_ = w, y0_ = h, x1_ = 0, y1_ = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const ImU32 c = cell_colour(g, cells[y * w + x], style, tint);
      pixels_[static_cast<std::size_t>(y * w + x)] = c;
      if (c & IM_COL32_A_MASK) {
        x0_ = std::min(x0_, x), y0_ = std::min(y0_, y);
        x1_ = std::max(x1_, x + 1), y1_ = std::max(y1_, y + 1);
      }
    }
  if (!texture_ || w != width_ || h != height_) {
    if (!texture_) {
      GLuint t = 0;
      glGenTextures(1, &t);
      texture_ = t;
    }
    glBindTexture(GL_TEXTURE_2D, texture_);
    // Nearest: a cell is a cell; smoothing would invent evidence between them.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels_.data());
    width_ = w;
    height_ = h;
    return;
  }
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, pixels_.data());
}

void GridTexture::draw(const Canvas& c, const hal::Pose2& frame, double res, ImU32 tint) const {
  if (!texture_ || x1_ <= x0_ || y1_ <= y0_) return;
  // Cell (x, y) spans [x - W/2, x + 1 - W/2] * res in the grid frame; texel row 0 is cell row
  // 0, the grid's lowest y, so uv (u0, v0) goes to the corner (-x, -y) of the rectangle.
  const double ax = (x0_ - 0.5 * width_) * res, bx = (x1_ - 0.5 * width_) * res;
  const double ay = (y0_ - 0.5 * height_) * res, by = (y1_ - 0.5 * height_) * res;
  const hal::Vec2 corners[4] = {frame.apply({ax, ay}), frame.apply({bx, ay}), frame.apply({bx, by}),
                                frame.apply({ax, by})};
  c.image(id(), corners, {static_cast<float>(x0_) / width_, static_cast<float>(y0_) / height_},
          {static_cast<float>(x1_) / width_, static_cast<float>(y1_) / height_}, tint);
}

void GridTexture::image(float px) const {
  // Flipped vertically: cell row 0 (lowest y) at the bottom.
  ImGui::Image(id(), {px, px * height_ / std::max(1, width_)}, {0, 1}, {1, 0});
}

void swatch(ImU32 colour, const char* label) {
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float s = ImGui::GetTextLineHeight();
  ImGui::GetWindowDrawList()->AddRectFilled(p, {p.x + s, p.y + s}, colour);
  ImGui::GetWindowDrawList()->AddRect(p, {p.x + s, p.y + s}, IM_COL32(160, 160, 160, 255));
  ImGui::Dummy({s, s});
  ImGui::SameLine();
  ImGui::TextUnformatted(label);
}

void grid_legend() {
  swatch(kOccupiedColour, "occupied");
  ImGui::SameLine();
  swatch(kFreeColour, "free");
  ImGui::SameLine();
  swatch(kUnknownColour, "unknown");
}

}  // namespace magellan::console
