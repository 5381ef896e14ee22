# Benchmarks (results and commands in docs/performance.md): one folder each; add your line below.
add_subdirectory(log)
add_subdirectory(race)
add_subdirectory(store)
add_subdirectory(exec)
add_subdirectory(corpus)
add_subdirectory(why)
