# `build/bench/log/log_bench`: the log writer's benchmark table (docs/performance.md, "Episode log").
add_executable(log_bench log_bench.cpp)
target_link_libraries(log_bench PRIVATE cramq_log Threads::Threads cramq_warnings)
