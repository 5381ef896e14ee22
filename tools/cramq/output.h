// Where the CLI's output goes, with every write checked (#14 item 11): a full disk or /dev/full is an
// error that names the path, exit 3, and never a file left half written or a temporary left behind.
#pragma once

#include <array>
#include <memory>
#include <ostream>
#include <streambuf>
#include <string>

#include "cramq/core/signal_cleanup.h"
#include "cramq/core/status.h"

namespace cramq::cli {

// A stream buffer over a file descriptor that remembers the errno of the first failed write; later
// writes are dropped. Line buffered when asked (a terminal), so that prompts and rows show as they
// come. Does not own the descriptor.
class FdOutputBuffer final : public std::streambuf {
 public:
  FdOutputBuffer(int fd, bool line_buffered) : fd_(fd), line_buffered_(line_buffered) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  ~FdOutputBuffer() override { drain(); }
  FdOutputBuffer(const FdOutputBuffer&) = delete;
  FdOutputBuffer& operator=(const FdOutputBuffer&) = delete;
  // The errno of the first write that failed; 0 when every write so far succeeded.
  int error() const { return error_; }
  // Drops what is buffered and not yet written (before the descriptor is closed unwritten).
  void discard() { setp(buffer_.data(), buffer_.data() + buffer_.size()); }

 protected:
  int_type overflow(int_type ch) override;
  std::streamsize xsputn(const char* s, std::streamsize n) override;
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain();
  int fd_;
  bool line_buffered_;
  int error_ = 0;
  std::array<char, 1 << 16> buffer_{};
};

// "standard output", and where it leads when that is a file or a device: "standard output (/dev/full)".
std::string standard_output_name();

// Flushes `out` and says whether every write to it succeeded; `name` is what a failure calls it:
// IOError "NAME: cannot write: <reason>".
Status check_written(std::ostream& out, const std::string& name);

// An output file that appears complete or not at all: written to a temporary beside `path`
// (`path.tmp-PID-N`), renamed over `path` by commit(). Destroyed without a successful commit, the
// temporary is removed and `path` is left as it was. A `path` that exists and is not a regular file
// (/dev/null, /dev/stdout, a FIFO) is written in place: renaming over a device would replace it.
class OutputFile {
 public:
  // IOError "PATH: cannot create: <reason>".
  static Result<std::unique_ptr<OutputFile>> create(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::ostream& stream() { return stream_; }
  // Flushes, closes and renames; IOError "PATH: cannot write: <reason>" (the temporary removed).
  Status commit();

 private:
  OutputFile(std::string path, std::string temporary, int fd);  // temporary "" = in place
  std::string path_, temporary_;
  SignalCleanup signal_cleanup_;  // the temporary, removed on SIGINT, SIGTERM and SIGHUP too
  int fd_;
  FdOutputBuffer buffer_;
  std::ostream stream_;
  bool committed_ = false;
};

// `text` written to `path` through an OutputFile.
Status write_output_file(const std::string& path, const std::string& text);

}  // namespace cramq::cli
