# magellan_hal: interfaces, frames, Nomad 200 units and configuration, built-in assets.
file(GLOB hal_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(magellan_hal STATIC ${hal_sources})
target_include_directories(magellan_hal PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(magellan_hal PUBLIC tomlplusplus::tomlplusplus)
file(GLOB embedded_assets CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/assets/robot/*.toml
     ${PROJECT_SOURCE_DIR}/assets/worlds/*.toml
     ${PROJECT_SOURCE_DIR}/assets/controller/*.toml)
magellan_embed(magellan_hal embedded_assets ${embedded_assets})

# magellan_sim: the simulator backend and world files.
file(GLOB sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
add_library(magellan_sim STATIC ${sim_sources})
target_link_libraries(magellan_sim PUBLIC magellan_hal)

# magellan_replay: the log-replay backend.
file(GLOB replay_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/replay/*.cpp)
if(replay_sources)
  add_library(magellan_replay STATIC ${replay_sources})
  target_link_libraries(magellan_replay PUBLIC magellan_hal)
endif()

# GCC 12 reports a false -Wrestrict inside libstdc++ for std::string concatenation at -O3
# (GCC bug 105329); the messages built in these files trip it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/hal/toml_reader.cpp PROPERTIES COMPILE_OPTIONS -Wno-restrict)
endif()
