# Helpers shared by the tests of every component (included as "common/<file>.h").

# The CLI runner: linked into every test by cramq_add_test.
add_library(cramq_test_runner STATIC cli_runner.cpp)
target_include_directories(cramq_test_runner PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(cramq_test_runner PRIVATE cramq_warnings)
target_compile_definitions(cramq_test_runner PRIVATE CRAMQ_CLI_PATH="$<TARGET_FILE:cramq>")

# The schema fixture: databases built row by row, for the tests that read the SQL tables.
add_library(cramq_fixture_db STATIC fixture_db.cpp)
target_include_directories(cramq_fixture_db PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(cramq_fixture_db PUBLIC cramq_core cramq_store SQLite::SQLite3 GTest::gtest PRIVATE cramq_warnings)
target_compile_definitions(cramq_fixture_db PRIVATE
  CRAMQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CRAMQ_BINARY_DIR="${PROJECT_BINARY_DIR}")
