# cramq_core: Status/Result, time and the Term value type, shared by every component.
add_library(cramq_core
  process_memory.cpp
  status.cpp
  term.cpp
  term_key.cpp
  text_file.cpp
  caret_excerpt.cpp
  display_text.cpp
  readable.cpp
  signal_cleanup.cpp
  time.cpp)
add_library(cramq::core ALIAS cramq_core)
target_include_directories(cramq_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cramq_core PUBLIC Eigen3::Eigen PRIVATE cramq_warnings)
