// Records (one JSON object each, keys in column order) written as CSV, JSON or JSON Lines, the same way
// by every command that prints records (docs/cli.md, "Formats"). Tables are each command's own: they
// are for reading, the other formats for programs.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "conventions.h"

namespace cramq::cli {

using Record = nlohmann::ordered_json;

// kCsv: a header row from the union of the records' keys in first-seen order, nested objects flattened
// to `key.sub` columns, arrays as their JSON text, null as an empty field. kJson: one array of the
// records, indented. kJsonl: one record per line. Strings must be valid UTF-8 (valid_utf8). kTable is a
// programming error here and writes nothing.
void write_records(RecordFormat format, const std::vector<Record>& records, std::ostream& out);

// One CSV field: quoted when it holds a separator, a quote or a line break.
std::string csv_field(const std::string& text);

}  // namespace cramq::cli
