# Store tests (label `store`): ctest --test-dir build-... -L store
cramq_add_test(NAME store_unit_tests
  SOURCES derived_test.cpp database_test.cpp
  LIBS cramq_store SQLite::SQLite3
  LABELS store)
target_include_directories(store_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/store)
cramq_add_test(NAME store_import_tests
  SOURCES importer_test.cpp pose_samples_test.cpp
  LIBS cramq_store cramq_log SQLite::SQLite3
  LABELS store)
cramq_add_test(NAME store_cli_tests
  SOURCES import_cli_test.cpp
  LIBS cramq_cli cramq_store cramq_log SQLite::SQLite3
  LABELS store cli)
add_dependencies(store_cli_tests cramq)
# SQLite write errors injected by a test VFS during import (issue 14).
cramq_add_test(NAME store_io_error_tests
  SOURCES io_error_test.cpp
  LIBS cramq_store cramq_log SQLite::SQLite3
  LABELS store)

# The import's decode thread against one thread, through the built binary (#20 item 2).
cramq_add_test(NAME store_threaded_import_tests
  SOURCES threaded_import_test.cpp
  LIBS cramq_store cramq_log SQLite::SQLite3
  LABELS store cli)
add_dependencies(store_threaded_import_tests cramq)
