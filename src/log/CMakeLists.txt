# cramq_log: the episode log format (docs/log-format.md), the Writer, the Reader, JSONL conversion.
add_library(cramq_log
  byte_source.cpp
  chunk_builder.cpp
  chunk_reader.cpp
  crc32c.cpp
  episode_clock.cpp
  file_sink.cpp
  inspect.cpp
  jsonl_convert.cpp
  jsonl_dump.cpp
  jsonl_terms.cpp
  reader.cpp
  record_codec.cpp
  records.cpp
  threaded_reader.cpp
  writer.cpp)
add_library(cramq::log ALIAS cramq_log)
target_link_libraries(cramq_log
  PUBLIC cramq_core Threads::Threads
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE zstd::libzstd_shared cramq_warnings)

# The C API as a shared library, for FFIs (Python ctypes, Common Lisp CFFI): include/cramq/log/cramq_log.h.
add_library(cramq_log_c SHARED c_api.cpp)
add_library(cramq::log_c ALIAS cramq_log_c)
target_link_libraries(cramq_log_c PRIVATE cramq_log cramq_warnings)
target_include_directories(cramq_log_c PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(cramq_log_c PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
