add_library(cramq_datalog_testing STATIC test_db.cpp kitchen_db.cpp)
target_link_libraries(cramq_datalog_testing PUBLIC cramq_datalog SQLite::SQLite3 GTest::gtest PRIVATE cramq_warnings)
target_compile_definitions(cramq_datalog_testing PRIVATE
  CRAMQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CRAMQ_BINARY_DIR="${PROJECT_BINARY_DIR}")

cramq_add_test(NAME datalog_answer_tests SOURCES answer_test.cpp LIBS cramq_datalog_testing GTest::gmock LABELS datalog)
