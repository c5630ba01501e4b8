# magellan_include_view(TARGET DIR...): the headers TARGET offers its users, and the only ones.
#
# Every target sees the headers of the folders it owns (DIR, relative to the repository root,
# not recursive) and of the targets it links, nothing else: a view of symbolic links under the
# build tree replaces one include root for the whole repository, so an include across a
# forbidden edge (docs/architecture.md) fails to compile. The CTest check `layering` states
# the same rule over the sources themselves.
function(magellan_include_view target)
  set(view "${CMAKE_BINARY_DIR}/include/${target}")
  foreach(dir IN LISTS ARGN)
    file(GLOB headers CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/${dir}/*.hpp")
    file(MAKE_DIRECTORY "${view}/${dir}")
    foreach(h IN LISTS headers)
      get_filename_component(name "${h}" NAME)
      file(CREATE_LINK "${h}" "${view}/${dir}/${name}" SYMBOLIC)
    endforeach()
  endforeach()
  target_include_directories(${target} PUBLIC "${view}")
endfunction()
