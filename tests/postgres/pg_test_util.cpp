#include "pg_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <regex>

namespace cramq::testing::pg {

namespace {

// Canonical queries, the same SQL on both backends (only the columns both schemas have).
struct Canonical {
  const char* table;
  const char* sql;
};

const Canonical kCanonical[] = {
    {"episodes",
     "SELECT uuid, name, scenario, wall_start_ns, duration_ns, metadata, source_file, integrity, "
     "chunks_read, "
     "chunks_dropped, bytes_dropped, events, events_dropped FROM episodes"},
    {"terms", "SELECT kind, functor, arity, text FROM terms WHERE kind <> 6"},
    {"term_args",
     "SELECT p.text, a.pos, c.text FROM term_args a JOIN terms p ON p.term = a.term JOIN terms c ON c.term = "
     "a.arg"},
    {"term_poses",
     "SELECT t.text, p.x, p.y, p.z, p.qw, p.qx, p.qy, p.qz FROM term_poses p "
     "JOIN terms t ON t.term = p.term"},
    {"tasks",
     "SELECT e.uuid, k.log_id, p.log_id, n.text, g.text, k.t_start, k.t_end, o.text, r.text FROM tasks k "
     "JOIN episodes e ON e.episode = k.episode LEFT JOIN tasks p ON p.task = k.parent JOIN terms n ON n.term "
     "= k.name LEFT JOIN terms g ON g.term = k.goal LEFT JOIN terms o ON o.term = k.outcome LEFT JOIN terms "
     "r "
     "ON r.term = k.result"},
    {"task_closure",
     "SELECT e.uuid, a.log_id, d.log_id, c.depth FROM task_closure c JOIN tasks a ON a.task = c.ancestor "
     "JOIN tasks d ON d.task = c.descendant JOIN episodes e ON e.episode = a.episode"},
    {"task_status",
     "SELECT e.uuid, k.log_id, s.text, ts.t_begin, ts.t_end FROM task_status ts JOIN tasks k ON k.task = "
     "ts.task JOIN episodes e ON e.episode = k.episode JOIN terms s ON s.term = ts.status"},
    {"failures",
     "SELECT e.uuid, f.log_id, k.log_id, c.text, f.t FROM failures f JOIN episodes e ON e.episode = "
     "f.episode "
     "JOIN tasks k ON k.task = f.task JOIN terms c ON c.term = f.class"},
    {"failure_attributes",
     "SELECT e.uuid, f.log_id, n.text, v.text FROM failure_attributes a JOIN failures f ON f.failure = "
     "a.failure JOIN episodes e ON e.episode = f.episode JOIN terms n ON n.term = a.name JOIN terms v ON "
     "v.term = a.value"},
    {"fluents",
     "SELECT e.uuid, n.text, v.text, f.t_begin, f.t_end FROM fluents f JOIN episodes e ON e.episode = "
     "f.episode JOIN terms n ON n.term = f.fluent JOIN terms v ON v.term = f.value"},
    {"designators",
     "SELECT e.uuid, d.log_id, d.type, d.t_created, t.text FROM designators d JOIN episodes e ON e.episode = "
     "d.episode JOIN terms t ON t.term = d.designator"},
    {"designator_properties",
     "SELECT t.text, p.text, x.t_begin, x.t_end FROM designator_properties x JOIN terms t ON t.term = "
     "x.designator JOIN terms p ON p.term = x.property"},
    {"designator_equates",
     "SELECT a.text, b.text, x.t FROM designator_equates x JOIN terms a ON a.term = x.designator JOIN terms "
     "b "
     "ON b.term = x.previous"},
    {"designator_newest",
     "SELECT a.text, b.text, x.t_begin, x.t_end FROM designator_newest x JOIN terms a ON a.term = "
     "x.designator JOIN terms b ON b.term = x.newest"},
    {"designator_chain",
     "SELECT a.text, b.text, x.t_from FROM designator_chain x JOIN terms a ON a.term = x.designator JOIN "
     "terms b ON b.term = x.member"},
    {"designator_values",
     "SELECT a.text, e.uuid, v.text, x.t_begin, x.t_end FROM designator_values x JOIN terms a ON a.term = "
     "x.designator JOIN episodes e ON e.episode = x.episode JOIN terms v ON v.term = x.value"},
    {"occasions",
     "SELECT e.uuid, t.text, o.t_begin, o.t_end FROM occasions o JOIN episodes e ON e.episode = o.episode "
     "JOIN terms t ON t.term = o.term"},
    {"events",
     "SELECT e.uuid, t.text, v.t FROM events v JOIN episodes e ON e.episode = v.episode JOIN terms t ON "
     "t.term = v.term"},
    {"poses",
     "SELECT e.uuid, f.text, p.t, p.t_end, p.x, p.y, p.z, p.qw, p.qx, p.qy, p.qz FROM poses p JOIN episodes "
     "e ON e.episode = p.episode JOIN terms f ON f.term = p.frame"},
    {"annotations",
     "SELECT e.uuid, a.key, a.text, a.t FROM annotations a JOIN episodes e ON e.episode = a.episode"},
    {"term_shapes",
     "SELECT functor, arity, inner_functor, inner_arity, terms, goal_tasks, occasions, max_duration FROM "
     "term_shapes"},
};

constexpr Oid kFloat8Oid = 701;

// A double with all its digits, the same text from either backend (PostgreSQL sends the shortest
// text that reads back exactly; parsed again here, it is the same double).
std::string exact(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

// Desig#N -> Desig[uuid/log_id], from the designators table.
const char* const kDesignatorNames =
    "SELECT d.designator, e.uuid, d.log_id FROM designators d JOIN episodes e ON e.episode = d.episode";

std::string rename_designators(const std::string& line, const std::map<std::string, std::string>& names) {
  static const std::regex kDesig("Desig#([0-9]+)");
  std::string out;
  auto begin = std::sregex_iterator(line.begin(), line.end(), kDesig);
  std::size_t last = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    out += line.substr(last, static_cast<std::size_t>(it->position()) - last);
    auto found = names.find((*it)[1].str());
    out += found != names.end() ? "Desig[" + found->second + "]" : "Desig[unknown " + (*it)[1].str() + "]";
    last = static_cast<std::size_t>(it->position() + it->length());
  }
  return out + line.substr(last);
}

template <typename Db>
Dump dump_any(Db db) {
  std::map<std::string, std::string> names;
  for (const std::string& line : rows(db, kDesignatorNames)) {
    const std::size_t bar = line.find('|');
    const std::size_t bar2 = line.find('|', bar + 1);
    names[line.substr(0, bar)] = line.substr(bar + 1, bar2 - bar - 1) + "/" + line.substr(bar2 + 1);
  }
  Dump out;
  for (const Canonical& c : kCanonical) {
    std::vector<std::string> lines = rows(db, c.sql);
    for (std::string& line : lines) line = rename_designators(line, names);
    std::sort(lines.begin(), lines.end());
    out.emplace_back(c.table, std::move(lines));
  }
  return out;
}

}  // namespace

std::string socket_dir() {
  std::ifstream in(CRAMQ_PG_STATE);
  std::string dir;
  std::getline(in, dir);
  if (dir.empty()) {
    ADD_FAILURE() << "no PostgreSQL test cluster: " << CRAMQ_PG_STATE
                  << " is missing; the CTest fixture postgres_cluster (tests/postgres/pg_cluster.sh) starts "
                     "it (run the tests through ctest)";
  }
  return dir;
}

PGconn* connect(const std::string& url) {
  PGconn* conn = PQconnectdb(url.c_str());
  EXPECT_EQ(PQstatus(conn), CONNECTION_OK) << url << ": " << PQerrorMessage(conn);
  return conn;
}

std::string fresh_database(const std::string& name) {
  const std::string dir = socket_dir();
  PGconn* admin = connect("postgresql://postgres@/postgres?host=" + dir);
  for (const std::string& sql :
       {"DROP DATABASE IF EXISTS " + name + " WITH (FORCE)", "CREATE DATABASE " + name}) {
    PGresult* r = PQexec(admin, sql.c_str());
    EXPECT_EQ(PQresultStatus(r), PGRES_COMMAND_OK) << sql << ": " << PQerrorMessage(admin);
    PQclear(r);
  }
  PQfinish(admin);
  return "postgresql://postgres@/" + name + "?host=" + dir;
}

std::vector<std::string> rows(PGconn* conn, const std::string& sql) {
  std::vector<std::string> out;
  PGresult* r = PQexec(conn, sql.c_str());
  EXPECT_EQ(PQresultStatus(r), PGRES_TUPLES_OK) << sql << ": " << PQerrorMessage(conn);
  for (int i = 0; i < PQntuples(r); ++i) {
    std::string line;
    for (int c = 0; c < PQnfields(r); ++c) {
      if (c) line += '|';
      if (PQgetisnull(r, i, c)) {
        line += "\\N";
      } else if (PQftype(r, c) == kFloat8Oid) {
        line += exact(std::strtod(PQgetvalue(r, i, c), nullptr));
      } else {
        line += PQgetvalue(r, i, c);
      }
    }
    out.push_back(std::move(line));
  }
  PQclear(r);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> rows(sqlite3* db, const std::string& sql) {
  std::vector<std::string> out;
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK)
      << sql << ": " << sqlite3_errmsg(db);
  while (st != nullptr && sqlite3_step(st) == SQLITE_ROW) {
    std::string line;
    for (int c = 0; c < sqlite3_column_count(st); ++c) {
      if (c) line += '|';
      if (sqlite3_column_type(st, c) == SQLITE_NULL) {
        line += "\\N";
      } else if (sqlite3_column_type(st, c) == SQLITE_FLOAT) {
        line += exact(sqlite3_column_double(st, c));
      } else {
        line += reinterpret_cast<const char*>(sqlite3_column_text(st, c));
      }
    }
    out.push_back(std::move(line));
  }
  sqlite3_finalize(st);
  std::sort(out.begin(), out.end());
  return out;
}

std::string scalar(PGconn* conn, const std::string& sql) {
  std::vector<std::string> r = rows(conn, sql);
  return r.empty() ? std::string() : r.front();
}

Dump dump(PGconn* conn) {
  return dump_any(conn);
}
Dump dump(sqlite3* db) {
  return dump_any(db);
}

}  // namespace cramq::testing::pg
