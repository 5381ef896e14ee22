# import_bench: cramq import throughput vs. SQLite's floor (docs/performance.md, "Import").
add_executable(import_bench import_bench.cpp)
target_link_libraries(import_bench PRIVATE cramq_store cramq_log SQLite::SQLite3 cramq_warnings)
# btcpp_import_bench: BehaviorTree.CPP .btlog/.btdb import vs. the same episodes as .cramlog (docs/btcpp.md).
add_executable(btcpp_import_bench btcpp_import_bench.cpp)
target_link_libraries(btcpp_import_bench PRIVATE cramq_store cramq_btcpp cramq_source cramq_log cramq_warnings)
target_compile_definitions(btcpp_import_bench PRIVATE CRAMQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
