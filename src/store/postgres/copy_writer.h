// Binary COPY FROM STDIN into one table (PostgreSQL's binary copy format: the "PGCOPY\n\377\r\n\0"
// signature, then per row a 16-bit field count and each field as a 32-bit length and its bytes in
// network order, -1 for NULL; a 16-bit -1 ends the data). Binary, not text: no escaping of names and
// strings from logs, no float formatting and parsing, and the server does not parse numbers.
// Usage: start(), then per row begin_row(columns) and one add_* per column in the COPY's column order,
// then finish(). The rows are sent in blocks of about 1 MiB; nothing is visible before the
// transaction commits. A Connection serves one CopyWriter at a time.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "connection.h"

namespace cramq::store::postgres {

class CopyWriter {
 public:
  explicit CopyWriter(Connection& connection) : connection_(connection) {}

  // Sends `COPY table (columns) FROM STDIN (FORMAT binary)`.
  Status start(const std::string& table, const std::string& columns);
  void begin_row(int columns);
  void add_int(std::int64_t v);
  void add_double(double v);
  void add_text(std::string_view v);  // text and bytea: the bytes as they are
  void add_null();
  // Ends the COPY; the server's error (a key violated, a row rejected) is reported here.
  Status finish();
  std::uint64_t rows() const { return rows_; }

 private:
  void put16(std::uint16_t v);
  void put32(std::uint32_t v);
  void put64(std::uint64_t v);
  Status flush();

  Connection& connection_;
  std::string buffer_;
  std::string sql_;
  std::uint64_t rows_ = 0;
  Status send_status_;
};

}  // namespace cramq::store::postgres
