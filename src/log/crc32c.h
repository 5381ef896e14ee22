// CRC32C (Castagnoli, reflected polynomial 0x82F63B78), as used by every checksum of the log format.
// Uses the SSE4.2 crc32 instruction when the CPU has it, slicing-by-8 tables otherwise; both give the
// same value. Internal to cramq_log.
#pragma once

#include <cstddef>
#include <cstdint>

namespace cramq::log::detail {

// Extends `crc` (the value returned for the bytes before) over `n` bytes; start with 0.
std::uint32_t crc32c_extend(std::uint32_t crc, const void* data, std::size_t n);
inline std::uint32_t crc32c(const void* data, std::size_t n) {
  return crc32c_extend(0, data, n);
}
// The portable table implementation, exposed so that tests can compare it with the hardware path.
std::uint32_t crc32c_extend_portable(std::uint32_t crc, const void* data, std::size_t n);

}  // namespace cramq::log::detail
