#include "output.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace cramq::cli {

bool FdOutputBuffer::drain() {
  const char* p = pbase();
  std::size_t left = static_cast<std::size_t>(pptr() - pbase());
  while (left > 0 && error_ == 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      error_ = errno;
    } else if (n == 0) {
      error_ = EIO;
    } else {
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  setp(buffer_.data(), buffer_.data() + buffer_.size());
  return error_ == 0;
}

FdOutputBuffer::int_type FdOutputBuffer::overflow(int_type ch) {
  if (!drain()) return traits_type::eof();
  if (traits_type::eq_int_type(ch, traits_type::eof())) return traits_type::not_eof(ch);
  *pptr() = traits_type::to_char_type(ch);
  pbump(1);
  if (line_buffered_ && traits_type::to_char_type(ch) == '\n' && !drain()) return traits_type::eof();
  return ch;
}

std::streamsize FdOutputBuffer::xsputn(const char* s, std::streamsize n) {
  if (error_ != 0) return 0;
  std::streamsize done = 0;
  while (done < n) {
    if (pptr() == epptr() && !drain()) return done;
    const std::streamsize room = std::min<std::streamsize>(epptr() - pptr(), n - done);
    std::memcpy(pptr(), s + done, static_cast<std::size_t>(room));
    pbump(static_cast<int>(room));
    done += room;
  }
  if (line_buffered_ && std::memchr(s, '\n', static_cast<std::size_t>(n)) != nullptr && !drain()) return 0;
  return done;
}

std::string standard_output_name() {
  std::error_code ec;
  const std::filesystem::path target = std::filesystem::read_symlink("/proc/self/fd/1", ec);
  // A pipe or socket ("pipe:[123]") says nothing a user could act on.
  if (ec || target.empty() || target.string().front() != '/') return "standard output";
  return "standard output (" + target.string() + ")";
}

Status check_written(std::ostream& out, const std::string& name) {
  out.flush();
  const auto* buffer = dynamic_cast<const FdOutputBuffer*>(out.rdbuf());
  const int error = buffer != nullptr ? buffer->error() : 0;
  if (out.good() && error == 0) return Status::ok();
  return Status::io_error(name + ": cannot write: " + (error != 0 ? std::strerror(error) : "write failed"));
}

OutputFile::OutputFile(std::string path, std::string temporary, int fd)
    : path_(std::move(path)),
      temporary_(std::move(temporary)),
      signal_cleanup_(temporary_),
      fd_(fd),
      buffer_(fd, false),
      stream_(&buffer_) {}

Result<std::unique_ptr<OutputFile>> OutputFile::create(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (S_ISDIR(st.st_mode)) return Status::io_error(path + ": cannot create: is a directory");
    const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd < 0) return Status::io_error(path + ": cannot create: " + std::strerror(errno));
    return std::unique_ptr<OutputFile>(new OutputFile(path, "", fd));
  }
  static std::atomic<int> counter{0};
  const std::string temporary = path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) return Status::io_error(path + ": cannot create: " + std::strerror(errno));
  return std::unique_ptr<OutputFile>(new OutputFile(path, temporary, fd));
}

OutputFile::~OutputFile() {
  buffer_.discard();
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !temporary_.empty()) ::unlink(temporary_.c_str());
}

Status OutputFile::commit() {
  Status written = check_written(stream_, path_);
  const int fd = fd_;
  fd_ = -1;
  // close() reports what a network file system deferred; the data is not durable before it succeeds.
  if (::close(fd) != 0 && written)
    written = Status::io_error(path_ + ": cannot write: " + std::strerror(errno));
  if (written && !temporary_.empty() && ::rename(temporary_.c_str(), path_.c_str()) != 0) {
    written = Status::io_error(path_ + ": cannot write: " + std::strerror(errno));
  }
  if (!written) {
    if (!temporary_.empty()) ::unlink(temporary_.c_str());
    return written;
  }
  committed_ = true;
  return Status::ok();
}

Status write_output_file(const std::string& path, const std::string& text) {
  auto file = OutputFile::create(path);
  if (!file) return file.status();
  (*file)->stream() << text;
  return (*file)->commit();
}

}  // namespace cramq::cli
