cramq_add_test(NAME cli_tests SOURCES cli_test.cpp LIBS cramq_cli LABELS cli)
