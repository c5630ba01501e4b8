// magellan-console: the operator console (docs/console.md). Straight-line like Dear ImGui's
// example_glfw_opengl3: the options and the model, a window with an OpenGL 3.3 context and
// Dear ImGui, the loop (input, the frame's ticks, the windows, render), shutdown. With
// --screenshot it draws into an off-screen framebuffer and exits after writing the PNG.
#include <GL/gl.h>
#include <malloc.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>

#include "console/frame_stats.hpp"
#include "console/offscreen.hpp"
#include "console/options.hpp"
#include "console/script.hpp"
#include "console/session.hpp"
#include "console/windows/windows.hpp"

using namespace magellan::console;
using Clock = std::chrono::steady_clock;

namespace {

// A window with an OpenGL 3.3 core context, hidden when only a screenshot is wanted.
GLFWwindow* open_window(const Options& opt, bool headless) {
  glfwSetErrorCallback([](int code, const char* what) { std::fprintf(stderr, "GLFW error %d: %s\n", code, what); });
  if (!glfwInit()) return nullptr;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_VISIBLE, headless ? GLFW_FALSE : GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(opt.width, opt.height, "magellan-console", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    return nullptr;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(headless ? 0 : 1);
  return window;
}

// The loop until the window closes, Quit, or (with --screenshot) the script has run and the
// PNG is written. Returns the exit status.
int run(GLFWwindow* window, const Options& opt, Session& session, std::optional<Script> script) {
  const bool headless = !opt.screenshot.empty();
  std::unique_ptr<Offscreen> offscreen;
  if (headless) offscreen = std::make_unique<Offscreen>(opt.width, opt.height);
  Desk desk(session.inspecting());
  ScriptRunner runner(script ? std::move(*script) : Script{},
                      {[&](std::optional<WindowId> w, bool open) { desk.show(w, open); },
                       [&](const std::string& place) { desk.select_place(place); }, [&] { desk.request_quit(); }});
  if (!runner.empty()) session.set_rate(Rate::kMax);  // a script runs as fast as it can unless it says
  FrameStats stats;
  int frames_after_script = 0;
  auto last = Clock::now();
  while (!glfwWindowShouldClose(window) && !desk.quit_requested()) {
    const auto start = Clock::now();
    glfwPollEvents();
    runner.pump(session);
    // A screenshot shows the session as the script left it: no tick runs after its last line.
    session.frame(std::chrono::duration<double>(start - last).count(), [&] {
      runner.pump(session);
      return !(headless && runner.done());
    });
    last = start;
    if (headless && runner.done()) session.set_rate(Rate::kPaused);
    if (runner.failed()) {
      std::fprintf(stderr, "magellan-console: %s\n", runner.error().c_str());
      if (headless) return 1;
      session.note(magellan::controller::core::Severity::kError, runner.error());
      runner = ScriptRunner(Script{}, {});
    }

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    if (headless) ImGui::GetIO().DisplaySize = {static_cast<float>(opt.width), static_cast<float>(opt.height)};
    ImGui::NewFrame();
    desk.draw(session.view(), session);
    ImGui::Render();
    int width = opt.width, height = opt.height;
    if (offscreen)
      offscreen->bind();
    else
      glfwGetFramebufferSize(window, &width, &height);
    glViewport(0, 0, width, height);
    const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];  // windows that overlap none show it
    glClearColor(bg.x, bg.y, bg.z, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (headless && runner.done() && ++frames_after_script >= opt.frames) {
      offscreen->write_png(opt.screenshot);
      std::printf("wrote %s (%d x %d) at tick %llu\n", opt.screenshot.c_str(), opt.width, opt.height,
                  static_cast<unsigned long long>(session.ticks()));
      break;
    }
    if (!headless) glfwSwapBuffers(window);  // a hidden window's buffer is never looked at
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    session.frame_took(ms);
    stats.add(ms);
  }
  if (opt.frame_stats) {
    std::printf("%s, %d x %d: ", reinterpret_cast<const char*>(glGetString(GL_RENDERER)), opt.width, opt.height);
    stats.print(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // A software renderer (Mesa's llvmpipe under Xvfb) allocates and frees megabytes a frame;
  // glibc's default gives memory freed at the top of the heap back to the system past 128 KiB,
  // so frame after frame paid the page faults of taking it again (at 10x with every window
  // open, half the frame time: docs/console.md, "Frame time"). Keep up to 64 MiB of it.
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  mallopt(M_TOP_PAD, 16 << 20);
  // Options, the script and the model: all of it fails before a window opens.
  Options opt;
  CLI::App app{"magellan-console " MAGELLAN_VERSION
               " - the MAGELLAN operator console: see the grids, matches and network, teach places, "
               "drive the robot (docs/console.md)"};
  add_options(app, opt);
  std::unique_ptr<Session> session;
  std::optional<Script> script;
  try {
    app.parse(argc, argv);
    finish_options(opt, argc, argv);
    if (!opt.script.empty()) script = load_script(opt.script);
    session = std::make_unique<Session>(SessionOptions{opt.world, opt.db, opt.seed, opt.people == "on", opt.command_line});
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "magellan-console: %s\n", e.what());
    return 1;
  }

  // Window, context, Dear ImGui with its GLFW and OpenGL 3 backends.
  const bool headless = !opt.screenshot.empty();
  GLFWwindow* window = open_window(opt, headless);
  if (!window) return 1;
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = headless ? nullptr : "magellan-console.ini";  // a screenshot: the default layout
  ImGui::StyleColorsDark();
  ImGui::GetStyle().Colors[ImGuiCol_WindowBg].w = 1.0f;  // the cleared framebuffer is this colour
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  // The font atlas is drawn texel for texel (glyphs land on whole pixels), so it needs no
  // bilinear filtering; without it a software renderer (Mesa's llvmpipe under Xvfb) fills
  // every window a quarter faster. Lines then take their anti-aliasing from geometry, which
  // needs no filtering either.
  ImGui_ImplOpenGL3_CreateDeviceObjects();
  glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(reinterpret_cast<std::intptr_t>(ImGui::GetIO().Fonts->TexID)));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  ImGui::GetStyle().AntiAliasedLinesUseTex = false;

  // Loop.
  int status = 0;
  try {
    status = run(window, opt, *session, std::move(script));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "magellan-console: %s\n", e.what());
    status = 1;
  }

  // Shutdown.
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return status;
}
