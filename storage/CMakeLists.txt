# magellan_storage: SQLite schema, migrations, stores; map file import/export.
file(GLOB storage_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(storage_sources)
  add_library(magellan_storage STATIC ${storage_sources})
  target_link_libraries(magellan_storage PUBLIC magellan_controller SQLiteCpp SQLite::SQLite3)
endif()
