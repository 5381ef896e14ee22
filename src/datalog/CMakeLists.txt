# cramq_datalog: the query language, Datalog compiled to SQL (docs/query-language.md).
add_library(cramq_datalog
  builtins.cpp
  check.cpp
  dependency_graph.cpp
  compiler.cpp
  connection.cpp
  csv_facts.cpp
  diagnostics.cpp
  engine.cpp
  lexer.cpp
  lower.cpp
  lower_builtins.cpp
  lower_holds.cpp
  lower_intervals.cpp
  median_aggregate.cpp
  parser.cpp
  plan.cpp
  pose_functions.cpp
  postgres_dialect.cpp
  postgres_session.cpp
  cached_statements.cpp
  provenance.cpp
  provenance_evidence.cpp
  provenance_format.cpp
  provenance_pattern.cpp
  provenance_terms.cpp
  provenance_witness.cpp
  resolve.cpp
  sql_dialect.cpp
  sqlite_dialect.cpp
  sqlite_session.cpp
  statistics_catalog.cpp
  table_names.cpp
  term_catalog.cpp
  unknown_constants.cpp
  value_renderer.cpp)
add_library(cramq::datalog ALIAS cramq_datalog)
# libpq for the PostgreSQL session (postgres_session.cpp); no ORM.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
target_link_libraries(cramq_datalog PUBLIC cramq_core cramq_store
  PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json cramq_warnings PkgConfig::LIBPQ)
target_compile_definitions(cramq_datalog PRIVATE
  CRAMQ_DATALOG_SOURCE_LIB="${PROJECT_SOURCE_DIR}/lib"
  CRAMQ_DATALOG_INSTALL_LIB="${CMAKE_INSTALL_FULL_DATADIR}/cramq/lib")
