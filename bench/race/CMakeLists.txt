# The race against SWI-Prolog and hand-written SQL (issue 6); bench/race/run.sh drives it. It needs
# the Datalog engine (a build of some components only has none).
if(TARGET cramq_datalog)
  add_executable(race_sql race_sql.cpp permutations.cpp)
  target_link_libraries(race_sql PRIVATE SQLite::SQLite3 cramq_datalog cramq_store cramq_warnings)
endif()
