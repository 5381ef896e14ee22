# why_bench: the cost of `cramq query --why` beside the query it explains (docs/performance.md, "Why").
add_executable(why_bench why_bench.cpp)
target_link_libraries(why_bench PRIVATE cramq_datalog cramq_store CLI11::CLI11 cramq_warnings)
target_compile_definitions(why_bench PRIVATE CRAMQ_CLI_PATH="$<TARGET_FILE:cramq>")
add_dependencies(why_bench cramq)
