# One Catch2 executable per source area, its tests mirroring the source tree (tests/hal/sim
# tests hal/sim). Every test case carries exactly one of the tags [unit], [integration],
# [gui] and [slow]; CTest labels follow the tags.
add_library(magellan_test_main OBJECT test_main.cpp)
target_link_libraries(magellan_test_main PUBLIC Catch2::Catch2)

# magellan_test_support: what tests (and benchmarks) share -- test worlds, the host loop with
# an event recorder, temporary databases, the allocation counter.
file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(magellan_test_support STATIC ${support_sources})
magellan_include_view(magellan_test_support tests/support)
target_link_libraries(magellan_test_support PUBLIC magellan_host_sim magellan_host_carmen magellan_host_replay)
# Data sets the tests use when present (reference maps, real robots' logs); a checkout beside
# the shared folder finds them, another build points here with -DMAGELLAN_SHARED_DATA_DIR.
set(MAGELLAN_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Optional data sets for the tests (maps/, carmen/); tests that need them skip when absent")
target_compile_definitions(magellan_test_support PUBLIC
  MAGELLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MAGELLAN_SHARED_DATA_DIR="${MAGELLAN_SHARED_DATA_DIR}")

function(magellan_test_area name)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  set(target test_${name})
  add_executable(${target} ${srcs} $<TARGET_OBJECTS:magellan_test_main>)
  target_link_libraries(${target} PRIVATE Catch2::Catch2 magellan_test_support ${ARGN})
  foreach(label unit integration gui slow)
    if(label STREQUAL "slow")
      set(spec "[slow]")
    else()
      set(spec "[${label}]~[slow]")
    endif()
    catch_discover_tests(${target} TEST_SPEC "${spec}" TEST_PREFIX "${name}: "
                         PROPERTIES LABELS ${label} TIMEOUT 1500
                         ENVIRONMENT "MAGELLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endfunction()

find_package(ZLIB REQUIRED)
magellan_test_area(hal magellan_sim magellan_carmen ZLIB::ZLIB)
magellan_test_area(controller magellan_controller)
magellan_test_area(storage magellan_storage)
magellan_test_area(host magellan_host_sim magellan_host_carmen)
magellan_test_area(architecture)
# The program's own tests run the built `magellan` as a user would.
magellan_test_area(app)
if(TARGET test_app)
  magellan_include_view(test_app tests/app)
  target_compile_definitions(test_app PRIVATE MAGELLAN_PROGRAM="$<TARGET_FILE:magellan>")
  add_dependencies(test_app magellan)
endif()

# The console's tests run the program (under a display: xvfb-run in CI) and read what it wrote.
if(MAGELLAN_CONSOLE)
  magellan_test_area(console PkgConfig::STB)
  # ... and `magellan navigate` on the database the console wrote.
  target_compile_definitions(test_console PRIVATE
    MAGELLAN_CONSOLE_PROGRAM="$<TARGET_FILE:magellan-console>" MAGELLAN_PROGRAM="$<TARGET_FILE:magellan>")
  add_dependencies(test_console magellan-console magellan)
endif()

# Golden replay logs (tests/data/replay, docs/replay.md): the maps their runs loaded are
# taught afresh (teaching is deterministic too: a different map is refused by its hash), then
# each log replays bit for bit with this build of the program and with a Debug build of it,
# whose state hashes must be the optimized build's. scripts/regen-golden remakes the logs.
if(TARGET magellan)
  set(golden_work ${CMAKE_BINARY_DIR}/replay_golden)
  set(golden_data ${PROJECT_SOURCE_DIR}/tests/data/replay)
  set(debug_tree ${CMAKE_BINARY_DIR}/debug)
  file(MAKE_DIRECTORY ${golden_work})
  add_test(NAME "replay: teach the golden logs' maps"
           COMMAND sh -c "rm -f ncarai.db* stanford.db* && \"$<TARGET_FILE:magellan>\" teach --world ncarai --db ncarai.db >/dev/null && \"$<TARGET_FILE:magellan>\" teach --world stanford --db stanford.db >/dev/null"
           WORKING_DIRECTORY ${golden_work})
  set_tests_properties("replay: teach the golden logs' maps" PROPERTIES FIXTURES_SETUP replay_maps LABELS integration TIMEOUT 600)
  # A Debug build of the program only (no tests, no benchmarks, no debug information: -O0 is
  # what differs), incremental after the first run. The first build took over 25 minutes on a
  # 2-core machine under a load of 17, hence the long limit.
  add_test(NAME "replay: build the program in Debug"
           COMMAND sh -c "${CMAKE_COMMAND} -S \"${PROJECT_SOURCE_DIR}\" -B \"${debug_tree}\" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O0 -DMAGELLAN_TESTS=OFF -DMAGELLAN_BENCH=OFF -DMAGELLAN_CONSOLE=OFF >/dev/null && ${CMAKE_COMMAND} --build \"${debug_tree}\" --target magellan -j2")
  set_tests_properties("replay: build the program in Debug" PROPERTIES FIXTURES_SETUP replay_debug LABELS integration TIMEOUT 3000)
  file(GLOB golden_logs CONFIGURE_DEPENDS ${golden_data}/*.mlog)
  foreach(log IN LISTS golden_logs)
    get_filename_component(name ${log} NAME_WE)
    string(REGEX MATCH "^[a-z]+" world ${name})
    add_test(NAME "replay: golden ${name}" COMMAND magellan replay ${log} --db ${golden_work}/${world}.db)
    set_tests_properties("replay: golden ${name}" PROPERTIES FIXTURES_REQUIRED replay_maps LABELS integration
                         PASS_REGULAR_EXPRESSION "replayed [1-9][0-9]* ticks, all matched")
    add_test(NAME "replay: golden ${name}, Debug build" COMMAND ${debug_tree}/app/magellan replay ${log} --db ${golden_work}/${world}.db)
    set_tests_properties("replay: golden ${name}, Debug build" PROPERTIES FIXTURES_REQUIRED "replay_maps;replay_debug"
                         LABELS integration PASS_REGULAR_EXPRESSION "replayed [1-9][0-9]* ticks, all matched")
  endforeach()
endif()
