# PostgreSQL backend tests (label `postgres`, #18). They run on a throwaway cluster that the CTest
# fixture `postgres_cluster` starts before them and stops after them, also when they fail
# (pg_cluster.sh: initdb in a temporary directory, a Unix socket only, as the user postgres when run
# as root). Without PostgreSQL's server binaries the fixture's setup fails, and so do these tests.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
set(CRAMQ_PG_STATE "${CMAKE_CURRENT_BINARY_DIR}/cluster-dir")

add_test(NAME postgres_cluster_start
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pg_cluster.sh start ${CRAMQ_PG_STATE})
set_tests_properties(postgres_cluster_start PROPERTIES FIXTURES_SETUP postgres_cluster LABELS postgres)
add_test(NAME postgres_cluster_stop
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pg_cluster.sh stop ${CRAMQ_PG_STATE})
set_tests_properties(postgres_cluster_stop PROPERTIES FIXTURES_CLEANUP postgres_cluster LABELS postgres)

add_library(cramq_pg_test_util STATIC pg_test_util.cpp)
target_link_libraries(cramq_pg_test_util PUBLIC PkgConfig::LIBPQ SQLite::SQLite3 GTest::gtest
  PRIVATE cramq_warnings)
target_compile_definitions(cramq_pg_test_util PRIVATE CRAMQ_PG_STATE="${CRAMQ_PG_STATE}")

# cramq_add_test's registration, plus the fixture every test of these executables requires.
function(cramq_add_postgres_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE cramq_pg_test_util cramq_test_runner GTest::gtest GTest::gtest_main
    cramq_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    CRAMQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CRAMQ_BINARY_DIR="${PROJECT_BINARY_DIR}"
    CRAMQ_CLI_PATH="$<TARGET_FILE:cramq>")
  add_dependencies(${name} cramq)
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS "postgres" FIXTURES_REQUIRED postgres_cluster
    DISCOVERY_TIMEOUT 60)
endfunction()

cramq_add_postgres_test(postgres_import_tests import_test.cpp)
target_link_libraries(postgres_import_tests PRIVATE cramq_store)
# The query engine on PostgreSQL against SQLite: the answer suite on the sample logs, and the CLI.
cramq_add_postgres_test(postgres_query_tests query_test.cpp)
target_link_libraries(postgres_query_tests PRIVATE cramq_datalog cramq_store cramq_datalog_testing)
# The 1,000 random programs of the datalog differential test, on PostgreSQL against SQLite.
cramq_add_postgres_test(postgres_random_program_tests random_programs_test.cpp)
target_link_libraries(postgres_random_program_tests PRIVATE cramq_datalog cramq_store cramq_datalog_testing)
