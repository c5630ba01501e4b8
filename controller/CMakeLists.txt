# magellan_controller: the deterministic core. It links the HAL interfaces only: no backend,
# no storage, no GUI, no clock, no file system (DESIGN.md section 2).
file(GLOB_RECURSE controller_sources CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/grid/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/match/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/recognition/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/localization/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/navigation/*.cpp)
add_library(magellan_controller STATIC ${controller_sources})
target_link_libraries(magellan_controller PUBLIC magellan_hal)
