find_package(SQLite3 REQUIRED)
# The export subcommand is compiled in directly (not through cramq_cli), so that these tests build and
# run with only the prolog component.
cramq_add_test(NAME prolog_tests
  SOURCES syntax_test.cpp export_test.cpp ${PROJECT_SOURCE_DIR}/tools/cramq/export_command.cpp
    ${PROJECT_SOURCE_DIR}/tools/cramq/output.cpp ${PROJECT_SOURCE_DIR}/tools/cramq/conventions.cpp
  LIBS cramq_prolog CLI11::CLI11 SQLite::SQLite3
  LABELS prolog)
target_include_directories(prolog_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/cramq)
