# magellan_host: what a host program does around the controller (teaching a simulated world,
# the run loop, the database side, reports); shared by the `magellan` program and the tests.
set(host_sources teaching.cpp map_db.cpp report.cpp)
list(TRANSFORM host_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
add_library(magellan_host STATIC ${host_sources})
target_link_libraries(magellan_host PUBLIC magellan_controller magellan_sim magellan_storage)
target_compile_definitions(magellan_host PUBLIC MAGELLAN_VERSION="${PROJECT_VERSION}")

# magellan: the headless onboard program, one file per subcommand.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM app_sources ${host_sources})
add_executable(magellan ${app_sources})
target_link_libraries(magellan PRIVATE magellan_host CLI11::CLI11)
if(TARGET magellan_replay)
  target_link_libraries(magellan PRIVATE magellan_replay)
endif()
