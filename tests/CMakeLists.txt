# One Catch2 executable per source area. Every test case carries exactly one of the tags
# [unit], [integration], [gui] and [slow]; CTest labels follow the tags.
add_library(magellan_test_main OBJECT test_main.cpp)
target_link_libraries(magellan_test_main PUBLIC Catch2::Catch2)

function(magellan_test_area name)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  set(target test_${name})
  add_executable(${target} ${srcs} $<TARGET_OBJECTS:magellan_test_main>)
  target_link_libraries(${target} PRIVATE Catch2::Catch2 ${ARGN})
  target_compile_definitions(${target} PRIVATE
    MAGELLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MAGELLAN_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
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

magellan_test_area(hal magellan_hal)
magellan_test_area(sim magellan_sim)
magellan_test_area(controller magellan_controller magellan_sim)
if(TARGET magellan_storage)
  magellan_test_area(storage magellan_storage magellan_sim)
endif()
magellan_test_area(app magellan_host)
if(TARGET magellan_replay)
  magellan_test_area(replay magellan_replay magellan_controller magellan_sim)
endif()
