# magellan_replay: replay logs (docs/replay.md) -- the format's records written and read with
# their CRCs, and the backend that plays a log as a robot.
find_package(ZLIB REQUIRED)
file(GLOB replay_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(magellan_replay STATIC ${replay_sources})
magellan_include_view(magellan_replay hal/replay)
target_link_libraries(magellan_replay PUBLIC magellan_hal magellan_hal_io PRIVATE ZLIB::ZLIB)
