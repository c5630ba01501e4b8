# magellan_carmen: CARMEN laser logs (the Radish data sets) read, gzip or plain, and played as a
# robot backend.
find_package(ZLIB REQUIRED)
file(GLOB carmen_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(magellan_carmen STATIC ${carmen_sources})
magellan_include_view(magellan_carmen hal/carmen)
target_link_libraries(magellan_carmen PUBLIC magellan_hal magellan_hal_io PRIVATE ZLIB::ZLIB)
