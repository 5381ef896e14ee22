cramq_add_test(NAME log_tests
  SOURCES round_trip_test.cpp
  LIBS cramq_log
  LABELS log)
