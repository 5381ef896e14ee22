# exec_bench: recording throughput and the cost of logging to a file vs. a null sink
# (docs/performance.md, "Executor").
add_executable(exec_bench exec_bench.cpp)
target_link_libraries(exec_bench PRIVATE cramq_exec cramq_log cramq_warnings)
