# cramq_store: the SQLite schema, the database handle and the importer (log -> tables).
# schema.sql is embedded into the library at configure time; editing it re-runs CMake.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS schema.sql)
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/schema.sql" CRAMQ_SCHEMA_SQL)
configure_file(schema_sql.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/schema_sql.cpp" @ONLY)
# The PostgreSQL backend's schema (postgres/schema.sql), embedded the same way. libpq only (no ORM).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS postgres/schema.sql)
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/postgres/schema.sql" CRAMQ_PG_SCHEMA_SQL)
configure_file(postgres/schema_sql.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/postgres_schema_sql.cpp" @ONLY)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)

add_library(cramq_store
  database.cpp
  derived.cpp
  planner_statistics.cpp
  pose_block.cpp
  pose_table.cpp
  rows.cpp
  postgres/connection.cpp
  postgres/copy_writer.cpp
  postgres/schema.cpp
  postgres/url.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/schema_sql.cpp"
  "${CMAKE_CURRENT_BINARY_DIR}/postgres_schema_sql.cpp")
target_include_directories(cramq_store PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/postgres)
add_library(cramq::store ALIAS cramq_store)
target_link_libraries(cramq_store PUBLIC cramq_core SQLite::SQLite3
  PRIVATE nlohmann_json::nlohmann_json cramq_warnings PkgConfig::LIBPQ)
# The importer reads logs; until the log library exists in the tree only the database part builds.
if(TARGET cramq_log)
  target_sources(cramq_store PRIVATE importer.cpp inputs.cpp pose_block_writer.cpp term_interner.cpp postgres/import.cpp)
  target_link_libraries(cramq_store PUBLIC cramq_log cramq_source)
endif()
