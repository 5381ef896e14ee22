#include "answer_format.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <optional>

#include "cramq/core/display_text.h"
#include "cramq/core/readable.h"

namespace cramq::cli {
namespace {

// What a table shows for a value: poses readable (also inside terms); control characters escaped and
// invalid UTF-8 as U+FFFD, so that a log's text cannot drive the terminal.
std::string table_cell(const datalog::Value& v, int precision) {
  if (v.kind == datalog::ValueKind::kPose || v.kind == datalog::ValueKind::kTerm)
    return display_text(readable_poses(v.text, precision));
  return display_text(v.text);
}

// The columns' widths, the widest narrowed one column at a time until a row fits `columns` (0: no
// limit); no column is narrowed below 8.
std::vector<std::size_t> fit_widths(std::vector<std::size_t> width, std::size_t columns) {
  if (columns == 0 || width.empty()) return width;
  std::size_t total = 2 * (width.size() - 1);
  for (std::size_t w : width) total += w;
  while (total > columns) {
    auto widest = std::max_element(width.begin(), width.end());
    if (*widest <= 8) break;
    --*widest;
    --total;
  }
  return width;
}

Record json_value(const datalog::Value& v) {
  switch (v.kind) {
    case datalog::ValueKind::kNull:
      return nullptr;
    case datalog::ValueKind::kNumber:
      // An integer result (a count, an integer sum) is a JSON integer (`921`, not `921.0`), exact in
      // all 64 bits; a real result stays a real even when integral (`avg` of 2 and 2 is `2.0`).
      if (std::int64_t n = 0; std::from_chars(v.text.data(), v.text.data() + v.text.size(), n).ptr ==
                                  v.text.data() + v.text.size() &&
                              !v.text.empty()) {
        return n;
      }
      return v.number;
    case datalog::ValueKind::kTime:
      return v.id;
    case datalog::ValueKind::kPose:
      if (auto p = parse_pose(v.text)) {
        return {{"x", p->x},   {"y", p->y},   {"z", p->z},  {"qx", p->qx},
                {"qy", p->qy}, {"qz", p->qz}, {"qw", p->qw}};
      }
      return valid_utf8(v.text);
    default:
      return valid_utf8(v.text);  // nlohmann throws on invalid UTF-8
  }
}

constexpr const char* kPoseFields[] = {"x", "y", "z", "qx", "qy", "qz", "qw"};

// CSV columns by the result's columns, the same whatever the first row holds: each column as text
// (times as integer ns), then `<column>.x` … `<column>.qw` when any of its values is a pose (empty for
// the others), then `<column>_text` for a time column with `time_text`.
void print_answer_csv(const datalog::QueryResult& result, bool time_text, std::ostream& out) {
  const std::size_t n = result.columns.size();
  std::vector<bool> poses(n, false), times(n, false);
  for (const auto& row : result.rows) {
    for (std::size_t i = 0; i < row.size() && i < n; ++i) {
      poses[i] = poses[i] || (row[i].kind == datalog::ValueKind::kPose && parse_pose(row[i].text));
      times[i] = times[i] || row[i].kind == datalog::ValueKind::kTime;
    }
  }
  std::vector<std::string> header;
  for (std::size_t i = 0; i < n; ++i) {
    header.push_back(result.columns[i]);
    if (poses[i])
      for (const char* f : kPoseFields) header.push_back(result.columns[i] + "." + f);
    if (times[i] && time_text) header.push_back(result.columns[i] + "_text");
  }
  for (std::size_t i = 0; i < header.size(); ++i) out << (i ? "," : "") << csv_field(valid_utf8(header[i]));
  out << "\n";
  for (const auto& row : result.rows) {
    std::vector<std::string> fields;
    for (std::size_t i = 0; i < n; ++i) {
      const datalog::Value* v = i < row.size() ? &row[i] : nullptr;
      const bool null = v == nullptr || v->kind == datalog::ValueKind::kNull;
      const bool time = !null && v->kind == datalog::ValueKind::kTime;
      fields.push_back(null ? std::string() : time ? std::to_string(v->id) : csv_field(valid_utf8(v->text)));
      if (poses[i]) {
        const auto pose = null || v->kind != datalog::ValueKind::kPose ? std::nullopt : parse_pose(v->text);
        const double numbers[] = {pose ? pose->x : 0,  pose ? pose->y : 0,  pose ? pose->z : 0,
                                  pose ? pose->qx : 0, pose ? pose->qy : 0, pose ? pose->qz : 0,
                                  pose ? pose->qw : 0};
        for (double number : numbers) fields.push_back(pose ? Record(number).dump() : std::string());
      }
      if (times[i] && time_text) fields.push_back(time ? csv_field(v->text) : std::string());
    }
    for (std::size_t i = 0; i < fields.size(); ++i) out << (i ? "," : "") << fields[i];
    out << "\n";
  }
}

}  // namespace

void print_answer_table(const datalog::QueryResult& result, const TableLayout& layout, std::ostream& out) {
  const std::size_t shown = std::min(layout.max_rows, result.rows.size());
  std::vector<std::vector<std::string>> cells;
  cells.reserve(shown + 1);
  std::vector<std::string> header;
  for (const std::string& c : result.columns) header.push_back(display_text(c));
  cells.push_back(std::move(header));
  for (std::size_t r = 0; r < shown; ++r) {
    std::vector<std::string> line;
    for (const datalog::Value& v : result.rows[r]) line.push_back(table_cell(v, layout.precision));
    line.resize(result.columns.size());
    cells.push_back(std::move(line));
  }
  std::vector<std::size_t> width(result.columns.size(), 0);
  for (const auto& line : cells)
    for (std::size_t c = 0; c < width.size(); ++c) width[c] = std::max(width[c], display_columns(line[c]));
  width = fit_widths(std::move(width), layout.columns);
  auto print_line = [&](const std::vector<std::string>& line) {
    std::string s;
    for (std::size_t c = 0; c < width.size(); ++c) {
      const std::string cell = truncate_columns(line[c], width[c]);
      s += cell;
      if (c + 1 < width.size()) s += std::string(width[c] - display_columns(cell) + 2, ' ');
    }
    out << s << "\n";
  };
  print_line(cells[0]);
  std::vector<std::string> rule;
  for (std::size_t w : width) rule.push_back(std::string(w, '-'));
  print_line(rule);
  for (std::size_t r = 1; r < cells.size(); ++r) print_line(cells[r]);
  if (shown < result.rows.size()) out << "\u2026 " << result.rows.size() - shown << " more (:all)\n";
}

Record answer_record(const datalog::QueryResult& result, const std::vector<datalog::Value>& row,
                     bool time_text) {
  Record record = Record::object();
  for (std::size_t i = 0; i < row.size() && i < result.columns.size(); ++i) {
    record[result.columns[i]] = json_value(row[i]);
    if (time_text && row[i].kind == datalog::ValueKind::kTime)
      record[result.columns[i] + "_text"] = row[i].text;
  }
  return record;
}

void print_answer_records(RecordFormat format, const datalog::QueryResult& result, bool time_text,
                          std::ostream& out) {
  if (format == RecordFormat::kTable) return;
  if (format == RecordFormat::kCsv) {
    print_answer_csv(result, time_text, out);  // columns from the answer, not from records
    return;
  }
  std::vector<Record> records;
  records.reserve(result.rows.size());
  for (const auto& row : result.rows) records.push_back(answer_record(result, row, time_text));
  if (format == RecordFormat::kJsonl) {
    write_records(format, records, out);
    return;
  }
  Record doc = Record::object();
  doc["columns"] = result.columns;
  doc["rows"] = std::move(records);
  doc["truncated"] = result.truncated;
  out << doc.dump(2, ' ', false, Record::error_handler_t::replace) << "\n";
}

}  // namespace cramq::cli
