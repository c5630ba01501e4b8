#include "console/offscreen.hpp"

#include <GL/gl.h>
#include <GL/glext.h>
#include <stb_image_write.h>

#include <stdexcept>
#include <vector>

namespace magellan::console {

Offscreen::Offscreen(int width, int height) : width_(width), height_(height) {
  GLuint fbo = 0, colour = 0;
  glGenFramebuffers(1, &fbo);
  glGenRenderbuffers(1, &colour);
  fbo_ = fbo;
  colour_ = colour;
  glBindRenderbuffer(GL_RENDERBUFFER, colour_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("cannot make a " + std::to_string(width) + " x " + std::to_string(height) +
                             " framebuffer for the screenshot");
}

Offscreen::~Offscreen() {
  const GLuint fbo = fbo_, colour = colour_;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &fbo);
  glDeleteRenderbuffers(1, &colour);
}

void Offscreen::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width_, height_);
}

void Offscreen::write_png(const std::string& path) const {
  std::vector<unsigned char> rgb(static_cast<std::size_t>(width_) * height_ * 3);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  // GL's rows start at the bottom, PNG's at the top.
  stbi_flip_vertically_on_write(1);
  if (!stbi_write_png(path.c_str(), width_, height_, 3, rgb.data(), width_ * 3))
    throw std::runtime_error("cannot write the screenshot " + path);
}

}  // namespace magellan::console
