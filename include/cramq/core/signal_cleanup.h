// Files a process must not leave behind when SIGINT, SIGTERM or SIGHUP ends it: scratch databases
// (with SQLite's -journal, -wal and -shm beside them), standard input spooled to a file, output
// written to a temporary before its rename. While a SignalCleanup lives, its path is registered; the
// handler unlinks every registered path and then lets the signal end the process as it would have
// (the default action, re-raised), so that the exit status still names the signal.
//
// The handler is installed, at the first registration, only for the signals whose disposition is
// still the default: a program that handles a signal itself (the repl's Ctrl-C) keeps its handler,
// and one that ignores it (a background job's SIGINT) keeps ignoring it. Registration is best effort:
// a path longer than 4 KiB, or more than 64 paths at once, is not registered (and is still removed
// by its owner on a normal exit). Thread-safe.
#pragma once

#include <string>

namespace cramq {

class SignalCleanup {
 public:
  // `sqlite_companions`: also remove `path` + "-journal", "-wal" and "-shm".
  explicit SignalCleanup(const std::string& path, bool sqlite_companions = false);
  ~SignalCleanup();
  SignalCleanup(const SignalCleanup&) = delete;
  SignalCleanup& operator=(const SignalCleanup&) = delete;

  // Whether the path is registered (false: too long, or no free slot).
  bool registered() const { return slot_ >= 0; }

 private:
  int slot_ = -1;
};

}  // namespace cramq
