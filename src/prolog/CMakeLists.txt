# cramq_prolog: a cramq database as Prolog facts (`cramq export --prolog`, docs/prolog-export.md).
add_library(cramq_prolog
  export.cpp
  syntax.cpp
  term_renderer.cpp)
target_link_libraries(cramq_prolog PUBLIC cramq_core cramq_store PRIVATE SQLite::SQLite3 cramq_warnings)
