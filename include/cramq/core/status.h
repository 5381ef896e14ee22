// Status and Result<T>: how every cramq library reports failure.
//
// Library functions never throw across their public API and never print; they return a Status (or a
// Result<T> holding either a value or a non-ok Status). Only the CLI maps a StatusCode to an exit code
// (tools/cramq/exit_codes.h). Messages carry their context (file, byte offset, line:column) so that
// one line is enough for the user.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace cramq {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,    // bad input from a user: a malformed query, a bad option, a bad JSONL line
  kNotFound,           // a file, episode or name that does not exist
  kCorruption,         // bytes that fail a checksum or do not parse as the format says
  kIOError,            // the operating system refused a read or write
  kNotSupported,       // a newer format or schema version, a feature not built in
  kTimeout,            // a deadline given by the caller passed
  kResourceExhausted,  // a ceiling on memory or temporary disk was reached
  kInternal,           // a bug in cramq or an unexpected error from a library it uses
};

const char* status_code_name(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;  // ok
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status ok() { return {}; }
  static Status invalid_argument(std::string m) { return {StatusCode::kInvalidArgument, std::move(m)}; }
  static Status not_found(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
  static Status corruption(std::string m) { return {StatusCode::kCorruption, std::move(m)}; }
  static Status io_error(std::string m) { return {StatusCode::kIOError, std::move(m)}; }
  static Status not_supported(std::string m) { return {StatusCode::kNotSupported, std::move(m)}; }
  static Status timeout(std::string m) { return {StatusCode::kTimeout, std::move(m)}; }
  static Status resource_exhausted(std::string m) { return {StatusCode::kResourceExhausted, std::move(m)}; }
  static Status internal(std::string m) { return {StatusCode::kInternal, std::move(m)}; }

  bool is_ok() const { return code_ == StatusCode::kOk; }
  explicit operator bool() const { return is_ok(); }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "Corruption: file.cramlog: byte 1234: chunk CRC mismatch"
  std::string to_string() const;
  // A copy whose message is prefixed with `context: `.
  Status with_context(const std::string& context) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

// Either a T or a non-ok Status. Accessing value() of an error Result is a programmer mistake (asserts).
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}         // NOLINT(google-explicit-constructor)
  Result(Status status) : data_(std::move(status)) {}  // NOLINT(google-explicit-constructor)

  bool is_ok() const { return data_.index() == 0; }
  explicit operator bool() const { return is_ok(); }
  const Status& status() const {
    static const Status kOkStatus;
    return is_ok() ? kOkStatus : std::get<1>(data_);
  }
  T& value() & { return std::get<0>(data_); }
  const T& value() const& { return std::get<0>(data_); }
  T&& value() && { return std::get<0>(std::move(data_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, Status> data_;
};

}  // namespace cramq

// Early return of a non-ok Status from a function returning Status or Result<T>.
#define CRAMQ_RETURN_IF_ERROR(expr)                   \
  do {                                                \
    ::cramq::Status cramq_status_ = (expr);           \
    if (!cramq_status_.is_ok()) return cramq_status_; \
  } while (false)
