// A framebuffer of a fixed size for headless screenshots: the console renders a frame into it
// instead of the window (whose pixels a display smaller than the window, such as a default
// Xvfb screen, would not hold) and writes it out as a PNG with stb_image_write.
#pragma once

#include <string>

namespace magellan::console {

class Offscreen {
 public:
  // Needs a current OpenGL 3 context; throws std::runtime_error when the framebuffer cannot
  // be made.
  Offscreen(int width, int height);
  ~Offscreen();
  Offscreen(const Offscreen&) = delete;
  Offscreen& operator=(const Offscreen&) = delete;

  // Renders into the framebuffer from now on.
  void bind() const;
  // Writes what was rendered, top row first, as an RGB PNG; throws on failure.
  void write_png(const std::string& path) const;

 private:
  unsigned fbo_ = 0, colour_ = 0;  // GLuint
  int width_, height_;
};

}  // namespace magellan::console
