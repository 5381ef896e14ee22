// The exit codes of every cramq subcommand; the only place where a StatusCode becomes a number.
// Documented in README.md ("Exit codes").
#pragma once

#include "cramq/core/status.h"

namespace cramq::cli {

enum ExitCode : int {
  kExitOk = 0,
  // The command ran and found what it looks for: `check` findings, `verify` damage, `diff` differences.
  kExitFindings = 1,
  // Bad input: usage errors, a malformed query, a wrong path, an unreadable or corrupted file.
  kExitBadInput = 2,
  // The command could not finish: an I/O error while writing, a query timeout or memory ceiling,
  // an internal error.
  kExitFailure = 3,
};

inline int exit_code_for(const Status& status) {
  switch (status.code()) {
    case StatusCode::kOk: return kExitOk;
    case StatusCode::kInvalidArgument:
    case StatusCode::kNotFound:
    case StatusCode::kCorruption:
    case StatusCode::kNotSupported: return kExitBadInput;
    case StatusCode::kIOError:
    case StatusCode::kTimeout:
    case StatusCode::kResourceExhausted:
    case StatusCode::kInternal: return kExitFailure;
  }
  return kExitFailure;
}

}  // namespace cramq::cli
