#include "file_sink.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace cramq::log::detail {
namespace {
std::string errno_text() {
  return std::strerror(errno);
}
}  // namespace

FileSink::~FileSink() {
  if (fd_ >= 0) ::close(fd_);
}

Status FileSink::open(const std::string& path, bool null_sink) {
  path_ = path;
  null_ = null_sink;
  offset_ = 0;
  if (null_) return Status::ok();
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) return Status::io_error(path + ": cannot create: " + errno_text());
  return Status::ok();
}

Status FileSink::write(const void* data, std::size_t n) {
  if (null_) {
    offset_ += n;
    return Status::ok();
  }
  if (fd_ < 0) return Status::io_error(path_ + ": write after close");
  const auto* p = static_cast<const std::uint8_t*>(data);
  while (n > 0) {
    ssize_t w = ::write(fd_, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return Status::io_error(path_ + ": write at byte " + std::to_string(offset_) + ": " + errno_text());
    }
    p += w;
    n -= static_cast<std::size_t>(w);
    offset_ += static_cast<std::uint64_t>(w);
  }
  return Status::ok();
}

Status FileSink::sync() {
  if (null_ || fd_ < 0) return Status::ok();
  if (::fdatasync(fd_) != 0) return Status::io_error(path_ + ": fdatasync: " + errno_text());
  return Status::ok();
}

Status FileSink::close() {
  if (null_ || fd_ < 0) return Status::ok();
  int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) return Status::io_error(path_ + ": close: " + errno_text());
  return Status::ok();
}

}  // namespace cramq::log::detail
