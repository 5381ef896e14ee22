// Random-access bytes for the reader: a file read with pread(2), or a buffer in memory (tests, fuzzing).
// Internal to cramq_log.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cramq/core/status.h"

namespace cramq::log::detail {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual std::uint64_t size() const = 0;
  // Reads exactly n bytes at offset (the caller keeps offset + n <= size()).
  virtual Status read(std::uint64_t offset, void* out, std::size_t n) = 0;
};

Result<std::unique_ptr<ByteSource>> open_file_source(const std::string& path);
std::unique_ptr<ByteSource> memory_source(std::vector<std::uint8_t> bytes);

}  // namespace cramq::log::detail
