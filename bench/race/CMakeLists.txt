# The race against SWI-Prolog and hand-written SQL (issue 6); bench/race/run.sh drives it.
add_executable(race_sql race_sql.cpp)
target_link_libraries(race_sql PRIVATE SQLite::SQLite3 cramq_warnings)
if(TARGET cramq_datalog)
  target_link_libraries(race_sql PRIVATE cramq_datalog)
  target_compile_definitions(race_sql PRIVATE CRAMQ_RACE_HAVE_ENGINE=1)
else()
  target_compile_definitions(race_sql PRIVATE CRAMQ_RACE_HAVE_ENGINE=0)
endif()
