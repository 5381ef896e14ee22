cramq_add_test(NAME exec_tests
  SOURCES decoded_log.cpp runtime_test.cpp scenario_test.cpp world_test.cpp
  LIBS cramq_exec
  LABELS exec)
cramq_add_test(NAME exec_record_tests
  SOURCES decoded_log.cpp record_command_test.cpp
  LIBS cramq_cli
  LABELS exec)
