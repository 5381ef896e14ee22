// Where the writer's bytes go: a Sink. The file sink writes with write(2); the null sink only counts
// bytes (for measuring); tests pass their own (an in-memory sink that fails at byte N) through
// detail::open_writer_with_sink (writer_testing.h). Internal to cramq_log; used only by the writer's
// background thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "cramq/core/status.h"

namespace cramq::log::detail {

class Sink {
 public:
  virtual ~Sink() = default;
  // Writes all n bytes or returns the error (what was written before it stays written).
  virtual Status write(const void* data, std::size_t n) = 0;
  virtual Status sync() = 0;
  virtual Status close() = 0;
  // Bytes written so far: the file offset of the next write.
  virtual std::uint64_t offset() const = 0;
};

// Creates (truncates) `path`; with `null_sink` nothing is opened and writes only count bytes.
Result<std::unique_ptr<Sink>> open_file_sink(const std::string& path, bool null_sink);

}  // namespace cramq::log::detail
