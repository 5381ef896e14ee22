# The corpus generator as a library, for bench/corpus/corpus_gen and tests/datalog/growth_test (which
# is configured before bench/, so both include this file and the first one defines the target).
if(NOT TARGET cramq_corpus)
  add_library(cramq_corpus STATIC ${CMAKE_CURRENT_LIST_DIR}/corpus.cpp)
  target_include_directories(cramq_corpus PUBLIC ${CMAKE_CURRENT_LIST_DIR})
  target_link_libraries(cramq_corpus PUBLIC cramq_core PRIVATE cramq_log cramq_exec cramq_warnings)
endif()
