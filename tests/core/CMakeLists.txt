cramq_add_test(NAME core_tests SOURCES term_test.cpp time_test.cpp LIBS cramq_core LABELS core)
