# corpus_gen: the race's second corpus (per-episode objects, deep task trees; bench/race/run.sh).
include(${CMAKE_CURRENT_SOURCE_DIR}/library.cmake)
add_executable(corpus_gen corpus_gen.cpp)
target_link_libraries(corpus_gen PRIVATE cramq_corpus CLI11::CLI11 cramq_warnings)
