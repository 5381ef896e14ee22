find_package(GTest REQUIRED)
include(GoogleTest)

# cramq_add_test(NAME name SOURCES ... LIBS ... [LABELS ...]): one GoogleTest executable, its tests
# registered one by one with CTest. Tests run with the source tree as working directory so that they
# can reach sample_logs/ and ../shared/.
function(cramq_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} cramq_test_runner GTest::gtest GTest::gtest_main cramq_warnings)
  # Helpers shared across components: #include "common/temp_dir.h", "common/cli_runner.h".
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${T_NAME} PRIVATE
    CRAMQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CRAMQ_BINARY_DIR="${PROJECT_BINARY_DIR}"
    CRAMQ_CLI_PATH="$<TARGET_FILE:cramq>")
  # Black-box tests run the binary (common/cli_runner.h): it is built before them.
  add_dependencies(${T_NAME} cramq)
  gtest_discover_tests(${T_NAME}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS "${T_LABELS}"
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(common)

foreach(component core log btcpp exec store datalog prolog report cli repl stdlib postgres)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt")
    add_subdirectory(${component})
  endif()
endforeach()
