# magellan_controller: the deterministic core. It links the HAL interfaces only: no backend,
# no storage, no GUI, no clock, no file system (docs/architecture.md).
set(controller_dirs base grid match map motion recognition localization navigation core)
set(controller_sources)
foreach(dir IN LISTS controller_dirs)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  list(APPEND controller_sources ${srcs})
endforeach()
add_library(magellan_controller STATIC ${controller_sources})
list(TRANSFORM controller_dirs PREPEND controller/)
magellan_include_view(magellan_controller ${controller_dirs})
# Eigen: fixed-size matrices only (least-squares fits, covariances), so the tick stays
# allocation-free.
target_link_libraries(magellan_controller PUBLIC magellan_hal Eigen3::Eigen)
