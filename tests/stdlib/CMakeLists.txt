find_package(SQLite3 REQUIRED)
# The standard library (lib/*.dl) on recorded episodes: `cramq record` / `dump` / `convert` / `import`
# through the built binary, then the rules through the engine.
cramq_add_test(NAME stdlib_tests SOURCES stdlib_test.cpp LIBS cramq_datalog SQLite::SQLite3 LABELS stdlib)
add_dependencies(stdlib_tests cramq)
