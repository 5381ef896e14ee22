# Store tests (label `store`): ctest --test-dir build-... -L store
cramq_add_test(NAME store_unit_tests
  SOURCES derived_test.cpp database_test.cpp
  LIBS cramq_store SQLite::SQLite3
  LABELS store)
target_include_directories(store_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/store)
cramq_add_test(NAME store_import_tests
  SOURCES importer_test.cpp
  LIBS cramq_store cramq_log SQLite::SQLite3
  LABELS store)
