# cramq_log: the episode log format (docs/log-format.md), the Writer, the Reader, JSONL conversion.
add_library(cramq_log
  byte_source.cpp
  chunk_builder.cpp
  crc32c.cpp
  file_sink.cpp
  reader.cpp
  records.cpp
  writer.cpp)
add_library(cramq::log ALIAS cramq_log)
target_link_libraries(cramq_log
  PUBLIC cramq_core Threads::Threads
  PRIVATE zstd::libzstd_shared nlohmann_json::nlohmann_json cramq_warnings)
