#include "records.h"

#include <algorithm>

namespace cramq::cli {
namespace {

void flatten(const std::string& prefix, const Record& value, Record& into) {
  if (value.is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it) {
      flatten(prefix.empty() ? it.key() : prefix + "." + it.key(), it.value(), into);
    }
    return;
  }
  into[prefix] = value;
}

std::string csv_value(const Record& value) {
  if (value.is_null()) return "";
  if (value.is_string()) return csv_field(value.get<std::string>());
  return csv_field(value.dump(-1, ' ', false, Record::error_handler_t::replace));
}

}  // namespace

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

void write_records(RecordFormat format, const std::vector<Record>& records, std::ostream& out) {
  switch (format) {
    case RecordFormat::kTable:
      return;
    case RecordFormat::kJson: {
      Record array = Record::array();
      for (const Record& r : records) array.push_back(r);
      out << array.dump(2, ' ', false, Record::error_handler_t::replace) << "\n";
      return;
    }
    case RecordFormat::kJsonl:
      for (const Record& r : records) out << r.dump(-1, ' ', false, Record::error_handler_t::replace) << "\n";
      return;
    case RecordFormat::kCsv: {
      std::vector<Record> flat;
      std::vector<std::string> columns;
      for (const Record& r : records) {
        Record f = Record::object();
        flatten("", r, f);
        for (auto it = f.begin(); it != f.end(); ++it) {
          if (std::find(columns.begin(), columns.end(), it.key()) == columns.end())
            columns.push_back(it.key());
        }
        flat.push_back(std::move(f));
      }
      for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << csv_field(columns[i]);
      out << "\n";
      for (const Record& f : flat) {
        for (std::size_t i = 0; i < columns.size(); ++i) {
          out << (i ? "," : "") << (f.contains(columns[i]) ? csv_value(f[columns[i]]) : std::string());
        }
        out << "\n";
      }
      return;
    }
  }
}

}  // namespace cramq::cli
