cramq_add_test(NAME core_tests SOURCES term_test.cpp time_test.cpp caret_excerpt_test.cpp LIBS cramq_core LABELS core)
# Its own main (prepare_process_heap must come before the process allocates), so not one executable
# with the tests above.
cramq_add_test(NAME process_memory_tests SOURCES process_memory_test.cpp LIBS cramq_core LABELS core)
