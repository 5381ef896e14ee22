# import_bench: cramq import throughput vs. SQLite's floor (docs/performance.md, "Import").
add_executable(import_bench import_bench.cpp)
target_link_libraries(import_bench PRIVATE cramq_store cramq_log SQLite::SQLite3 cramq_warnings)
