# magellan_hal: the interfaces every backend and the controller share -- frames, geometry,
# the seeded generator, the robot's description, the Nomad 200's native units. No
# dependencies: the controller links this and nothing else of the HAL.
add_library(magellan_hal STATIC nomad200_units.cpp)
magellan_include_view(magellan_hal hal)

add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(carmen)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/replay/CMakeLists.txt)
  add_subdirectory(replay)
endif()
