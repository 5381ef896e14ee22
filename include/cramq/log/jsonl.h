// JSON Lines interchange for episode logs (`cramq dump`, `cramq convert`); the schema is in
// docs/log-format.md, "JSON Lines". The first line is the header ({"type":"header", ...}); every other
// line is one event with its symbols and terms resolved inline, so each line stands alone.
// dump -> convert -> dump reproduces the dump byte for byte.
// Thread-safety: none of these share state; use one Reader per call.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "cramq/core/status.h"
#include "cramq/core/term.h"
#include "cramq/log/reader.h"
#include "cramq/log/records.h"
#include "cramq/log/writer.h"

namespace cramq::log {

// Term <-> JSON: an atom is a JSON string; an integer a JSON integer; a float a JSON number with a
// fraction or exponent ({"float":"nan"|"inf"|"-inf"} when not finite); {"string": s};
// {"functor": F, "args": [...]}; {"designator": id}; {"pose": [x, y, z, qw, qx, qy, qz]}.
nlohmann::ordered_json term_to_json(const Term& term);
// Error: InvalidArgument with a message saying what is wrong (no position; the caller adds it).
Result<Term> term_from_json(const nlohmann::ordered_json& json);

// The header line of a log.
nlohmann::ordered_json header_to_json(const EpisodeHeader& header);
// One event record as a JSON object, resolving ids through `reader`'s tables. Definitions
// (SymbolDef, TermDef) give a null json.
nlohmann::ordered_json event_to_json(const Reader& reader, const Record& record);

struct DumpStats {
  std::uint64_t lines = 0;  // header included
};
// Writes the header line and one line per event from the reader's current position to the end.
// Damage is reported through the reader's Reporter as usual; the status is not ok only when the file
// could not be read (IOError) or `out` failed.
Result<DumpStats> dump_jsonl(Reader& reader, std::ostream& out);

struct ConvertOptions {
  Compression compression = Compression::kZstd;
};
struct ConvertStats {
  std::uint64_t lines = 0;
  std::uint64_t events = 0;
};
// Reads JSON Lines from `in` (named `in_name` in messages) and writes the log `out_path`. On any bad
// line the error is InvalidArgument "in_name:line: what is wrong" and no file is left at out_path
// (the log is written to a temporary file next to it and renamed at the end).
Result<ConvertStats> convert_jsonl(std::istream& in, const std::string& in_name, const std::string& out_path,
                                   const ConvertOptions& options = {});
Result<ConvertStats> convert_jsonl_file(const std::string& in_path, const std::string& out_path,
                                        const ConvertOptions& options = {});

}  // namespace cramq::log
