# libFuzzer targets (configure with clang and -DCRAMQ_BUILD_FUZZ=ON; tests/fuzz/run.sh does it all).
# run.sh runs every target added with cramq_add_fuzzer below, splitting its time budget between them;
# a target may have a seed generator `<target>_seeds DIR` (run before fuzzing) and committed seeds in
# tests/fuzz/corpus/<target>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CRAMQ_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
endif()

function(cramq_add_fuzzer NAME)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${NAME} ${F_SOURCES})
  target_link_libraries(${NAME} PRIVATE ${F_LIBS} cramq_warnings)
  target_compile_options(${NAME} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${NAME} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

# -- fuzz targets: one line each --
cramq_add_fuzzer(fuzz_datalog_parser SOURCES datalog_parser_fuzz.cpp LIBS cramq_datalog)
target_include_directories(fuzz_datalog_parser PRIVATE ${PROJECT_SOURCE_DIR}/src/datalog)
cramq_add_fuzzer(fuzz_log_reader SOURCES log_reader_fuzz.cpp LIBS cramq_log)

# The pose block decoder on the bytes of a damaged or foreign database's pose_blocks row.
cramq_add_fuzzer(fuzz_pose_block SOURCES pose_block_fuzz.cpp LIBS cramq_store)
target_include_directories(fuzz_pose_block PRIVATE ${PROJECT_SOURCE_DIR}/src/store)

add_executable(fuzz_log_reader_seeds log_reader_seeds.cpp)
target_link_libraries(fuzz_log_reader_seeds PRIVATE cramq_log cramq_warnings)

# Record level: the input's chunk payloads are framed with valid CRCs by the harness.
cramq_add_fuzzer(fuzz_log_records SOURCES log_records_fuzz.cpp LIBS cramq_log)
target_include_directories(fuzz_log_records PRIVATE ${PROJECT_SOURCE_DIR}/src/log)
add_executable(fuzz_log_records_seeds log_records_seeds.cpp)
target_link_libraries(fuzz_log_records_seeds PRIVATE cramq_log cramq_warnings)
target_include_directories(fuzz_log_records_seeds PRIVATE ${PROJECT_SOURCE_DIR}/src/log)
