// Where the writer's bytes go: a file written with write(2), or nowhere (null sink, for measuring).
// Internal to cramq_log; used only by the writer's background thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "cramq/core/status.h"

namespace cramq::log::detail {

class FileSink {
 public:
  FileSink() = default;
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;
  ~FileSink();

  // Creates (truncates) `path`; with `null_sink` nothing is opened and writes only count bytes.
  Status open(const std::string& path, bool null_sink);
  Status write(const void* data, std::size_t n);
  Status sync();
  Status close();
  std::uint64_t offset() const { return offset_; }

 private:
  int fd_ = -1;
  bool null_ = false;
  std::string path_;
  std::uint64_t offset_ = 0;
};

}  // namespace cramq::log::detail
