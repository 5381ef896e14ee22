#include "csv_facts.h"

#include <algorithm>
#include <fstream>
#include <optional>
#include <sstream>

#include "connection.h"
#include "cramq/core/text_file.h"
#include "lexer.h"
#include "parser.h"
#include "table_names.h"

namespace cramq::datalog {

namespace {

struct CsvField {
  std::string text;
  std::size_t column = 1;  // where the text starts on its line, from 1 (for the errors)
};

// One CSV line -> fields, splitting at commas outside quotes and parentheses (terms contain commas).
std::vector<CsvField> split_csv(const std::string& line) {
  std::vector<CsvField> out;
  std::size_t start = 0;
  std::string cur;
  int depth = 0;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    char c = line[i];
    if (quoted) {
      cur += c;
      if (c == '\\' && i + 1 < line.size())
        cur += line[++i];
      else if (c == '"')
        quoted = false;
      continue;
    }
    if (c == '"') quoted = true;
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (c == ',' && depth == 0) {
      out.push_back(CsvField{cur, start + 1});
      start = i + 1;
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(CsvField{cur, start + 1});
  for (CsvField& field : out) {
    std::string& f = field.text;
    while (!f.empty() && (f.back() == ' ' || f.back() == '\r' || f.back() == '\t')) f.pop_back();
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) {
      f.erase(f.begin());
      ++field.column;
    }
  }
  return out;
}

// True when `name` lexes as exactly one Capitalized identifier (what a program can name).
bool is_relation_name(const std::string& name) {
  SourceSet sources;
  int src = sources.add("--facts", name);
  DiagnosticSink sink(sources);
  std::vector<Token> tokens = lex(src, sources.get(src).text, sink);
  return !sink.has_errors() && tokens.size() == 2 && tokens[0].kind == TokenKind::kUpper &&
         tokens[0].text == name && tokens[1].kind == TokenKind::kEnd;
}

// A CSV field as the SQL value of its column's type.
SqlParam csv_value(const Expr& e, Type type, DatabaseTermCatalog& catalog) {
  SqlParam p;
  if (type == Type::kString) {
    p.kind = SqlParam::Kind::kText;
    p.s = e.name;
  } else if ((type == Type::kNumber || type == Type::kTime) && e.kind == ExprKind::kFloat) {
    p.kind = SqlParam::Kind::kReal;
    p.d = e.fval;
  } else if (type == Type::kNumber || type == Type::kTime || type == Type::kWallTime) {
    p.i = e.ival;
  } else {
    p.i = catalog.id(e);
  }
  return p;
}

}  // namespace

bool CsvData::per_run() const {
  return std::find(types.begin(), types.end(), Type::kTerm) != types.end();
}

std::string CsvData::table() const {
  return csv_table_name(PredicateDef::key_of(name, false, static_cast<std::size_t>(arity)));
}

Result<CsvData> read_facts(const FactsFile& facts) {
  CsvData data;
  data.name = facts.predicate;
  data.path = facts.path;
  if (!is_relation_name(facts.predicate)) {
    return Status::invalid_argument("--facts " + facts.predicate + "=" + facts.path +
                                    ": the relation name must be one Capitalized identifier (letters, "
                                    "digits and `_`, starting with an uppercase letter)");
  }
  // A FIFO or /dev/zero is refused before it is read, and the size is capped (#14 item 14).
  auto text = read_text_file(facts.path, "facts file");
  if (!text) return text.status();
  std::istringstream in(std::move(*text));
  std::string line;
  int line_no = 0;
  SourceSet sources;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r" || line[0] == '#') continue;
    std::vector<CsvField> fields = split_csv(line);
    if (data.arity == 0) {
      data.arity = static_cast<int>(fields.size());
      // A header row: every field a lowercase name (a constant is never lowercase).
      bool header = std::all_of(fields.begin(), fields.end(), [](const CsvField& f) {
        return !f.text.empty() && f.text[0] >= 'a' && f.text[0] <= 'z';
      });
      if (header) continue;
    }
    if (static_cast<int>(fields.size()) != data.arity)
      return Status::invalid_argument(facts.path + ":" + std::to_string(line_no) + ": " +
                                      std::to_string(fields.size()) + " fields, expected " +
                                      std::to_string(data.arity));
    std::vector<Expr> row;
    for (const CsvField& f : fields) {
      int src = sources.add(facts.path, f.text);
      DiagnosticSink sink(sources);
      std::vector<Token> tokens = lex(src, sources.get(src).text, sink);
      std::optional<Expr> e = sink.has_errors() ? std::nullopt : parse_constant(tokens, sink);
      if (!e) {
        // The column of what is wrong inside the field (a wall-clock time's month), on the file's line.
        const Diagnostic* d = sink.diagnostics().empty() ? nullptr : &sink.diagnostics().front();
        const std::size_t column = f.column + (d && d->col > 0 ? static_cast<std::size_t>(d->col - 1) : 0);
        std::string why = d ? d->message : "not a constant";
        return Status::invalid_argument(facts.path + ":" + std::to_string(line_no) + ":" +
                                        std::to_string(column) + ": field `" + f.text + "`: " + why);
      }
      row.push_back(*e);
    }
    data.rows.push_back(std::move(row));
  }
  if (data.arity == 0) return Status::invalid_argument(facts.path + ": no facts");
  for (int i = 0; i < data.arity; ++i) {
    std::vector<const Expr*> column;
    for (const auto& row : data.rows) column.push_back(&row[static_cast<std::size_t>(i)]);
    data.types.push_back(fact_column_type(column));
  }
  return data;
}

Status load_facts(SqlSession& session, const CsvData& data, DatabaseTermCatalog& catalog) {
  std::string insert = "INSERT INTO " + session.dialect().temp_table(data.table()) + " VALUES (0";
  for (int i = 0; i < data.arity; ++i) insert += ", " + session.dialect().param(i + 1);
  insert += ")";
  auto st = session.prepare(insert);
  if (!st) return st.status();
  // A savepoint, not BEGIN: a run holds its read transaction open (QueryEngine::run).
  CRAMQ_RETURN_IF_ERROR(session.exec("SAVEPOINT cramq_csv"));
  std::vector<SqlParam> params(static_cast<std::size_t>(data.arity));
  for (const auto& row : data.rows) {
    for (std::size_t i = 0; i < row.size(); ++i) params[i] = csv_value(row[i], data.types[i], catalog);
    if (Status status = (*st)->start(params); !status) {
      (void)session.exec("ROLLBACK TO cramq_csv");
      (void)session.exec("RELEASE cramq_csv");
      return status;
    }
  }
  return session.exec("RELEASE cramq_csv");
}

}  // namespace cramq::datalog
