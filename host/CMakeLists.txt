# magellan_host: what runs around the controller on any backend -- the run loop, the map <->
# database, run records, reports. magellan_host_sim: its simulation part (teaching a
# simulated world, routes and trials, errors against the simulated truth), linked only by
# hosts that run the simulator.
file(GLOB host_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(magellan_host STATIC ${host_sources})
magellan_include_view(magellan_host host)
target_link_libraries(magellan_host PUBLIC magellan_storage magellan_controller magellan_hal_io)
target_compile_definitions(magellan_host PUBLIC MAGELLAN_VERSION="${PROJECT_VERSION}")

file(GLOB host_sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
add_library(magellan_host_sim STATIC ${host_sim_sources})
magellan_include_view(magellan_host_sim host/sim)
target_link_libraries(magellan_host_sim PUBLIC magellan_host magellan_sim)

# magellan_host_carmen: the host's CARMEN part (the log's truth: tracks, places and trials,
# errors against the corrected poses), linked by hosts that replay logs.
file(GLOB host_carmen_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/carmen/*.cpp)
add_library(magellan_host_carmen STATIC ${host_carmen_sources})
magellan_include_view(magellan_host_carmen host/carmen)
target_link_libraries(magellan_host_carmen PUBLIC magellan_host magellan_carmen)

# magellan_host_replay: recording a run into a replay log and replaying one (docs/replay.md),
# over the log format and backend of hal/replay.
file(GLOB host_replay_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/replay/*.cpp)
add_library(magellan_host_replay STATIC ${host_replay_sources})
magellan_include_view(magellan_host_replay host/replay)
target_link_libraries(magellan_host_replay PUBLIC magellan_host magellan_replay)
