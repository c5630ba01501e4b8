# magellan-console: the operator console (docs/console.md). This folder is the only part of the
# build that needs GLFW, OpenGL and Dear ImGui; the headless preset never configures it.
# Debian's libimgui-dev ships the library with its GLFW and OpenGL 3 backends, and its
# pkg-config file brings stb (stb_image_write for screenshots).
find_package(OpenGL REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
# GLOBAL: the console's tests decode its screenshots with stb_image.
pkg_check_modules(STB REQUIRED IMPORTED_TARGET GLOBAL stb)

file(GLOB console_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/windows/*.cpp)
add_executable(magellan-console ${console_sources})
magellan_include_view(magellan-console console console/windows)
# Every GL entry point the console calls directly (textures, a framebuffer for screenshots) is
# exported by libGL itself; the prototypes come from glext.h.
target_compile_definitions(magellan-console PRIVATE GL_GLEXT_PROTOTYPES GLFW_INCLUDE_NONE)
target_link_libraries(magellan-console PRIVATE magellan_host_sim CLI11::CLI11 PkgConfig::IMGUI
                      PkgConfig::STB glfw OpenGL::GL)
