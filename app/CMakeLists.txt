# magellan: the headless onboard program, one file per subcommand.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(magellan ${app_sources})
magellan_include_view(magellan app)
target_link_libraries(magellan PRIVATE magellan_host_sim magellan_host_carmen CLI11::CLI11)
target_link_libraries(magellan PRIVATE magellan_host_replay)
