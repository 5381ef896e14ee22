#include "copy_writer.h"

#include <bit>
#include <cstring>

namespace cramq::store::postgres {

namespace {

constexpr std::size_t kBlockBytes = 1 << 20;
constexpr char kSignature[] = "PGCOPY\n\377\r\n\0";

void put_be(std::string& out, std::uint64_t v, int bytes) {
  char b[8];
  for (int i = bytes - 1; i >= 0; --i) {
    b[i] = static_cast<char>(v & 0xff);
    v >>= 8;
  }
  out.append(b, static_cast<std::size_t>(bytes));
}

}  // namespace

Status CopyWriter::start(const std::string& table, const std::string& columns) {
  sql_ = "COPY " + table + " (" + columns + ") FROM STDIN (FORMAT binary)";
  PGresult* result = PQexec(connection_.get(), sql_.c_str());
  const bool ok = result != nullptr && PQresultStatus(result) == PGRES_COPY_IN;
  Status status = ok ? Status::ok() : connection_.error(result, sql_);
  PQclear(result);
  CRAMQ_RETURN_IF_ERROR(status);
  buffer_.assign(kSignature, sizeof kSignature - 1);  // 11 bytes: the signature includes its NUL
  put32(0);                                           // flags
  put32(0);                                           // header extension length
  rows_ = 0;
  return Status::ok();
}

// Network byte order (big-endian), whatever the host's.
void CopyWriter::put16(std::uint16_t v) {
  put_be(buffer_, v, 2);
}
void CopyWriter::put32(std::uint32_t v) {
  put_be(buffer_, v, 4);
}
void CopyWriter::put64(std::uint64_t v) {
  put_be(buffer_, v, 8);
}

void CopyWriter::begin_row(int columns) {
  if (buffer_.size() >= kBlockBytes && send_status_) send_status_ = flush();
  put16(static_cast<std::uint16_t>(columns));
  ++rows_;
}

void CopyWriter::add_int(std::int64_t v) {
  put32(8);
  put64(static_cast<std::uint64_t>(v));
}

void CopyWriter::add_double(double v) {
  put32(8);
  put64(std::bit_cast<std::uint64_t>(v));
}

void CopyWriter::add_text(std::string_view v) {
  put32(static_cast<std::uint32_t>(v.size()));
  buffer_.append(v.data(), v.size());
}

void CopyWriter::add_null() {
  put32(0xffffffffu);
}

Status CopyWriter::flush() {
  if (buffer_.empty()) return Status::ok();
  if (PQputCopyData(connection_.get(), buffer_.data(), static_cast<int>(buffer_.size())) != 1) {
    return connection_.error(nullptr, sql_);
  }
  buffer_.clear();
  return Status::ok();
}

Status CopyWriter::finish() {
  put16(0xffff);
  Status sent = send_status_ ? flush() : send_status_;
  const char* abort_reason = sent ? nullptr : "cramq: sending the rows failed";
  if (PQputCopyEnd(connection_.get(), abort_reason) != 1 && sent) sent = connection_.error(nullptr, sql_);
  Status status = Status::ok();
  while (PGresult* result = PQgetResult(connection_.get())) {
    if (PQresultStatus(result) != PGRES_COMMAND_OK && status) status = connection_.error(result, sql_);
    PQclear(result);
  }
  send_status_ = Status::ok();
  buffer_.clear();
  if (!sent) return sent;
  return status;
}

}  // namespace cramq::store::postgres
