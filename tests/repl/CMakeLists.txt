find_package(SQLite3 REQUIRED)
# Runs the built `cramq` on a pseudo-terminal (forkpty, libutil).
cramq_add_test(NAME repl_tests SOURCES repl_test.cpp LIBS SQLite::SQLite3 util LABELS repl)
add_dependencies(repl_tests cramq)
