#include "connection.h"

#include <cstdlib>
#include <cstring>

namespace cramq::store::postgres {

namespace {

struct ResultDeleter {
  void operator()(PGresult* r) const { PQclear(r); }
};
using ResultPtr = std::unique_ptr<PGresult, ResultDeleter>;

void ignore_notice(void*, const char*) {}

std::string first_line(const char* text) {
  std::string out = text != nullptr ? text : "";
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  const std::size_t newline = out.find('\n');
  if (newline != std::string::npos) out.resize(newline);
  return out;
}

}  // namespace

std::int64_t Rows::integer(std::size_t row, std::size_t column) const {
  const auto& value = rows.at(row).at(column);
  return value ? std::strtoll(value->c_str(), nullptr, 10) : 0;
}

std::string Rows::text(std::size_t row, std::size_t column) const {
  const auto& value = rows.at(row).at(column);
  return value ? *value : std::string();
}

Result<std::unique_ptr<Connection>> Connection::connect(const std::string& url, const std::string& display) {
  PGconn* conn = PQconnectdb(url.c_str());
  if (conn == nullptr) return Status::io_error(display + ": cannot connect: out of memory");
  if (PQstatus(conn) != CONNECTION_OK) {
    std::string reason = first_line(PQerrorMessage(conn));
    PQfinish(conn);
    return Status::io_error(display + ": cannot connect: " + reason);
  }
  PQsetNoticeProcessor(conn, ignore_notice, nullptr);
  std::unique_ptr<Connection> out(new Connection(conn, display));
  // Times and numbers as cramq writes them, whatever the server's or role's defaults are.
  CRAMQ_RETURN_IF_ERROR(
      out->exec("SET client_encoding = 'UTF8'; SET extra_float_digits = 3; "
                "SET client_min_messages = warning"));
  return out;
}

Connection::~Connection() {
  PQfinish(conn_);
}

Status Connection::error(const PGresult* result, const std::string& sql) const {
  const char* state = result != nullptr ? PQresultErrorField(result, PG_DIAG_SQLSTATE) : nullptr;
  std::string message = result != nullptr ? first_line(PQresultErrorMessage(result)) : "";
  if (message.empty()) message = first_line(PQerrorMessage(conn_));
  if (message.rfind("ERROR:  ", 0) == 0) message = message.substr(8);
  const std::string head = sql.substr(0, 60);
  std::string text = display_ + ": " + message + (head.empty() ? "" : " (in `" + head + "...`)");
  const std::string code = state != nullptr ? state : "";
  if (PQstatus(conn_) != CONNECTION_OK || code.rfind("08", 0) == 0 || code == "40001" || code == "40P01" ||
      code.rfind("53", 0) == 0 || code == "55P03" || code == "57014") {
    return code == "57014" ? Status::timeout(text) : Status::io_error(text);
  }
  // A data exception is the log's bytes (a name that is not UTF-8, say): bad input. A constraint the
  // server enforces beyond cramq's schema is the server refusing, not the log being bad.
  if (code.rfind("22", 0) == 0) return Status::invalid_argument(text);
  return Status::internal(text);
}

Status Connection::exec(const std::string& sql) {
  ResultPtr result(PQexec(conn_, sql.c_str()));
  const ExecStatusType status = result ? PQresultStatus(result.get()) : PGRES_FATAL_ERROR;
  if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK) return error(result.get(), sql);
  return Status::ok();
}

Result<Rows> Connection::query(const std::string& sql,
                               const std::vector<std::optional<std::string>>& params) {
  std::vector<const char*> values;
  values.reserve(params.size());
  for (const auto& p : params) values.push_back(p ? p->c_str() : nullptr);
  ResultPtr result(PQexecParams(conn_, sql.c_str(), static_cast<int>(values.size()), nullptr, values.data(),
                                nullptr, nullptr, 0));
  const ExecStatusType status = result ? PQresultStatus(result.get()) : PGRES_FATAL_ERROR;
  if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK) return error(result.get(), sql);
  Rows rows;
  const int n = PQntuples(result.get());
  const int columns = PQnfields(result.get());
  rows.rows.resize(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) {
    auto& row = rows.rows[static_cast<std::size_t>(r)];
    row.reserve(static_cast<std::size_t>(columns));
    for (int c = 0; c < columns; ++c) {
      if (PQgetisnull(result.get(), r, c)) {
        row.emplace_back(std::nullopt);
      } else {
        row.emplace_back(std::string(PQgetvalue(result.get(), r, c),
                                     static_cast<std::size_t>(PQgetlength(result.get(), r, c))));
      }
    }
  }
  return rows;
}

void Connection::rollback() {
  if (PQtransactionStatus(conn_) == PQTRANS_IDLE) return;
  PQclear(PQexec(conn_, "ROLLBACK"));
}

}  // namespace cramq::store::postgres
