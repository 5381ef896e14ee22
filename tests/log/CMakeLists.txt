cramq_add_test(NAME log_tests
  SOURCES round_trip_test.cpp damage_test.cpp crash_test.cpp jsonl_test.cpp reliability_test.cpp fault_injection_test.cpp
    content_chunks_test.cpp threaded_reader_test.cpp episode_clock_test.cpp record_codec_test.cpp
  LIBS cramq_log
  LABELS log)
# The damage tests build bytes with the library's own CRC and field helpers.
target_include_directories(log_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/log)

# Black-box tests of the log subcommands of the built binary.
cramq_add_test(NAME log_cli_tests SOURCES cli_log_test.cpp record_crash_test.cpp convert_many_test.cpp LIBS cramq_log LABELS log)
add_dependencies(log_cli_tests cramq)

# The C API from a C program.
add_executable(log_c_api_test c_api_test.c)
target_link_libraries(log_c_api_test PRIVATE cramq_log_c cramq_warnings)
set_target_properties(log_c_api_test PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
add_test(NAME LogCApi.CProgramLogsAndVerifiesAnEpisode COMMAND log_c_api_test ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(LogCApi.CProgramLogsAndVerifiesAnEpisode PROPERTIES LABELS log)

# The Python ctypes example logs an episode; the C++ reader (through `cramq verify`) reads it back.
# Not in sanitizer builds: an uninstrumented python3 cannot dlopen an ASan-instrumented library (ASan
# must be the first library loaded). The normal build runs it; the C API's memory safety is covered
# under the sanitizers by LogCApi.CProgramLogsAndVerifiesAnEpisode.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND AND NOT CRAMQ_SANITIZE)
  add_test(NAME LogPython.CtypesExampleLogsAnEpisodeThatVerifies
    COMMAND sh -c "\"$1\" \"$2\" --lib \"$3\" \"$4\" && \"$5\" verify \"$4\" && \"$5\" info \"$4\" | grep -q 'python-demo'"
      sh ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/python/cramq_log.py $<TARGET_FILE:cramq_log_c>
      ${CMAKE_CURRENT_BINARY_DIR}/python_demo.cramlog $<TARGET_FILE:cramq>)
  set_tests_properties(LogPython.CtypesExampleLogsAnEpisodeThatVerifies PROPERTIES LABELS log)
endif()

# The install test lives in tests/install (tests/CMakeLists.txt does not list it). Not in sanitizer
# builds: its external consumer is built without -fsanitize and cannot link the instrumented libraries;
# it tests packaging, which the normal build covers.
if(NOT CRAMQ_SANITIZE)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/install ${PROJECT_BINARY_DIR}/tests/install)
endif()
