// cramq::log::Reader — streaming, CRC-checked reading of an episode log, with salvage.
//
// Memory stays bounded by one chunk (plus the interning tables) whatever the file size.
// Damage handling (each case in docs/log-format.md, "Reading damaged files"): a torn tail — the normal
// result of a crash — yields every complete chunk and one report "truncated at byte N". A chunk whose
// CRC fails is dropped whole (its length field is then not trusted); the reader reports the byte
// offset and the bytes skipped and resumes at the next sync marker whose chunk verifies. The first
// chunk must be sequence 0 and each one follows the previous (gaps are reported, a repeated chunk is
// dropped); the summary and trailer are checked against the chunks read. A second file header (two
// logs concatenated) ends the episode: the rest is reported as skipped, never mixed in. Records of
// unknown type are skipped (a newer minor version). A newer major version is refused by open(), and so
// is a path that is not a regular file (without blocking on a FIFO). Events whose symbol or term ids
// were defined only in a dropped chunk are dropped too and counted; so are poses with a NaN component.
// The reader never prints: it tells the Reporter it is given. Not thread-safe; one reader per thread.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/core/term.h"
#include "cramq/log/records.h"

namespace cramq::log {

class Reporter {
 public:
  virtual ~Reporter() = default;
  // `bytes` were skipped starting at file offset `offset`; `reason` says why, in one line.
  virtual void corruption(std::uint64_t offset, std::uint64_t bytes, const std::string& reason) = 0;
  // The file ends inside a chunk (or before the summary) at `offset`.
  virtual void truncated(std::uint64_t offset, const std::string& reason) = 0;
};

enum class Integrity : std::uint8_t { kComplete = 0, kTruncated = 1, kDamaged = 2 };
const char* integrity_name(Integrity integrity);  // "complete", "truncated", "damaged"

struct ReadStats {
  Integrity integrity = Integrity::kComplete;  // kDamaged wins over kTruncated
  std::uint64_t chunks_read = 0;
  std::uint64_t chunks_dropped = 0;
  std::uint64_t bytes_dropped = 0;
  std::uint64_t records = 0;          // all records yielded, definitions included
  std::uint64_t events = 0;           // event records yielded
  std::uint64_t events_dropped = 0;   // yielded nothing because an id they use was lost
  std::uint64_t unknown_records = 0;  // skipped: type unknown to this reader
  std::uint64_t values_rejected = 0;  // pose samples and pose terms with a NaN or infinite component
  std::uint64_t bytes_uncompressed = 0;
  std::uint64_t file_bytes = 0;
  bool has_summary = false;
  TimeNs first_time = 0;
  TimeNs last_time = 0;
};

struct ReaderOptions {
  // Decode on a thread of the Reader's own: file reads, CRCs, zstd and record decoding run ahead of
  // the caller (a few thousand records, in batches), so that the caller's work on the records
  // overlaps the decoding. The caller still sees one Reader used from one thread, the same records
  // and reports in the same order; stats() runs ahead of the records yielded by up to one batch
  // and is exact once next() returned false or an error.
  bool decode_thread = false;
};

class Reader {
 public:
  // Opens and reads the header. Errors: NotFound, IOError, Corruption (not a cramq log: "bad magic"),
  // NotSupported (newer major version). `reporter` may be null (reports are then only counted) and
  // must outlive the reader.
  static Result<std::unique_ptr<Reader>> open(const std::string& path, Reporter* reporter = nullptr);
  static Result<std::unique_ptr<Reader>> open(const std::string& path, Reporter* reporter,
                                              const ReaderOptions& options);
  // The same over bytes in memory (tests, fuzzing); `name` appears in messages in place of a path.
  static Result<std::unique_ptr<Reader>> open_bytes(std::vector<std::uint8_t> bytes,
                                                    Reporter* reporter = nullptr,
                                                    const std::string& name = "<memory>");
  virtual ~Reader() = default;

  virtual const EpisodeHeader& header() const = 0;

  // The next record, definitions (SymbolDef, TermDef) included, in file order. Returns false at the end
  // of the file; damage is reported through the Reporter, never returned as an error. An error is
  // returned only when the file cannot be read at all any more (IOError).
  virtual Result<bool> next(Record& record) = 0;

  // Interning tables as far as read: valid for ids defined by records already returned.
  virtual std::string_view symbol(SymbolId id) const = 0;
  virtual Term term(TermId id) const = 0;
  virtual const TermDef* term_def(TermId id) const = 0;  // nullptr when not (yet) defined

  virtual const ReadStats& stats() const = 0;
};

}  // namespace cramq::log
