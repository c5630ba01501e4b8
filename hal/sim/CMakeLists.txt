# magellan_sim: the simulator backend and world files.
file(GLOB sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(magellan_sim STATIC ${sim_sources})
magellan_include_view(magellan_sim hal/sim)
target_link_libraries(magellan_sim PUBLIC magellan_hal magellan_hal_io)
