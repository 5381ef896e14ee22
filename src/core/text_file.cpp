#include "cramq/core/text_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace cramq {
namespace {

const char* kind_of(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

Result<std::string> read_text_file(const std::string& path, const std::string& what, std::size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    if (errno == ENOENT || errno == ENOTDIR) return Status::not_found(path + ": no such file");
    return Status::io_error(path + ": cannot read: " + std::strerror(errno));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return Status::io_error(path + ": cannot read: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) return Status::invalid_argument(path + ": " + what + " is a directory");
  if (!S_ISREG(st.st_mode)) {
    return Status::invalid_argument(path + ": " + what + " is not a regular file (" + kind_of(st.st_mode) +
                                    ")");
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size > max_bytes) {
    return Status::invalid_argument(path + ": " + what + " is " + std::to_string(size) +
                                    " bytes; the limit is " + std::to_string(max_bytes) + " bytes");
  }
  // Regular files do not block; the limit also holds if the file grows while it is read.
  std::string text;
  text.resize(size);
  std::size_t got = 0;
  for (;;) {
    if (got == text.size()) text.resize(text.size() + 4096);
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      return Status::io_error(path + ": cannot read: " + std::strerror(errno));
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
    if (got > max_bytes) {
      return Status::invalid_argument(path + ": " + what + " grew past the limit of " +
                                      std::to_string(max_bytes) + " bytes while it was read");
    }
  }
  text.resize(got);
  return text;
}

}  // namespace cramq
