# magellan_storage: SQLite schema, migrations, stores; map file import/export.
file(GLOB storage_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(magellan_storage STATIC ${storage_sources})
magellan_include_view(magellan_storage storage)
target_link_libraries(magellan_storage PUBLIC magellan_controller magellan_hal_io SQLiteCpp SQLite::SQLite3)
