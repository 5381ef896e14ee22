cramq_add_test(NAME log_tests
  SOURCES round_trip_test.cpp damage_test.cpp crash_test.cpp
  LIBS cramq_log
  LABELS log)
# The damage tests build bytes with the library's own CRC and field helpers.
target_include_directories(log_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/log)
