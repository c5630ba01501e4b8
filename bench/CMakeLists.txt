# Google Benchmark programs: speed is measured here, never in timed tests. They build their
# scenes with the test support library, as the tests do.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS bench_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE magellan_test_support benchmark::benchmark)
endforeach()
