# magellan_hal_io: what backends and hosts read from files -- TOML configuration with
# file:line errors, the robot configuration, ROS map_server PGM/YAML, the built-in assets.
file(GLOB io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(magellan_hal_io STATIC ${io_sources})
magellan_include_view(magellan_hal_io hal/io)
target_link_libraries(magellan_hal_io PUBLIC magellan_hal tomlplusplus::tomlplusplus)
file(GLOB embedded_assets CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/assets/robot/*.toml
     ${PROJECT_SOURCE_DIR}/assets/worlds/*.toml
     ${PROJECT_SOURCE_DIR}/assets/controller/*.toml)
magellan_embed(magellan_hal_io embedded_assets ${embedded_assets})

# GCC 12 reports a false -Wrestrict inside libstdc++ for std::string concatenation at -O3
# (GCC bug 105329); the messages built in this file trip it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/toml_reader.cpp PROPERTIES COMPILE_OPTIONS -Wno-restrict)
endif()
