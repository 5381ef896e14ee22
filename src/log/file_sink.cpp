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

class FileSink final : public Sink {
 public:
  FileSink(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;
  ~FileSink() override {
    if (fd_ >= 0) ::close(fd_);
  }

  Status write(const void* data, std::size_t n) override {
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

  Status sync() override {
    if (fd_ < 0) return Status::ok();
    if (::fdatasync(fd_) != 0) return Status::io_error(path_ + ": fdatasync: " + errno_text());
    return Status::ok();
  }

  Status close() override {
    if (fd_ < 0) return Status::ok();
    int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) return Status::io_error(path_ + ": close: " + errno_text());
    return Status::ok();
  }

  std::uint64_t offset() const override { return offset_; }

 private:
  int fd_;
  std::string path_;
  std::uint64_t offset_ = 0;
};

class NullSink final : public Sink {
 public:
  Status write(const void*, std::size_t n) override {
    offset_ += n;
    return Status::ok();
  }
  Status sync() override { return Status::ok(); }
  Status close() override { return Status::ok(); }
  std::uint64_t offset() const override { return offset_; }

 private:
  std::uint64_t offset_ = 0;
};

}  // namespace

Result<std::unique_ptr<Sink>> open_file_sink(const std::string& path, bool null_sink) {
  if (null_sink) return std::unique_ptr<Sink>(std::make_unique<NullSink>());
  int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Status::io_error(path + ": cannot create: " + errno_text());
  return std::unique_ptr<Sink>(std::make_unique<FileSink>(fd, path));
}

}  // namespace cramq::log::detail
