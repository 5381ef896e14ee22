// Reading a whole text file a user named (rule files, CSV facts, baselines) without hanging or
// exhausting memory on what is not a regular file (#14 item 14): /dev/zero, a FIFO, a directory.
#pragma once

#include <cstddef>
#include <string>

#include "cramq/core/status.h"

namespace cramq {

// The largest text file read by default: far above any rule file or fact table written by hand.
inline constexpr std::size_t kTextFileLimit = std::size_t{64} << 20;

// Reads the file at `path`. It is opened non-blocking (so a FIFO without a writer does not block the
// open) and checked with fstat before anything is read: only a regular file is read. `what` names the
// file's role in messages ("rule file", "baseline"). Errors, each naming the path:
//   NotFound        "PATH: no such file"
//   InvalidArgument "PATH: WHAT is a directory" / "... is not a regular file (a FIFO)" /
//                   "... is N bytes; the limit is M bytes"
//   IOError         "PATH: cannot read: <reason>" (permissions, an I/O error)
Result<std::string> read_text_file(const std::string& path, const std::string& what = "file",
                                   std::size_t max_bytes = kTextFileLimit);

}  // namespace cramq
