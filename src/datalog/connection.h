// The engine's SQLite connection: what makes a connection safe and bounded for running compiled
// programs, and the statement helpers of the SQLite session (sqlite_session.cpp), through which the
// engine runs SQL on SQLite.
//
// A prepared connection: SQLITE_DBCONFIG_DEFENSIVE, an authorizer that allows reads of every schema
// and writes only to `temp` (where the iteration driver and `--facts` tables live), a progress handler
// that interrupts a statement once its run's Deadline has passed, and the pose functions and `median`
// aggregate the compiled SQL calls.
#pragma once

#include <sqlite3.h>

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include "cramq/core/status.h"
#include "lower.h"

namespace cramq::datalog {

// When a run must stop. Checked by SQLite's progress handler (every 10,000 VM steps) and between the
// iteration driver's rounds.
struct Deadline {
  std::chrono::steady_clock::time_point end;
  bool active = false;
  bool fired = false;

  void start(double seconds);  // seconds <= 0: no deadline
  void stop() { active = false; }
  // True (and fired) once the deadline has passed.
  bool expired();
};

// Configures `db` (an open read-only connection) for the engine. `deadline` must outlive the
// connection's use.
Status prepare_connection(sqlite3* db, Deadline* deadline);
// Undoes what prepare_connection registered that holds engine state (call before closing).
void release_connection(sqlite3* db);

// Runs exactly one SQL statement to completion. `sql` holding a second statement is refused
// (InvalidArgument): nothing is ever run through sqlite3_exec's multi-statement path, so text pasted
// into a statement cannot start another. SQLite's errors come back as sqlite_error().
Status run_statement(sqlite3* db, std::string_view sql);
// The connection's last error as Internal ("SQLite: message").
Status sqlite_error(sqlite3* db);

// Binds one compiled parameter to position `idx` (1-based).
void bind_param(sqlite3_stmt* st, int idx, const SqlParam& p);
// Binds a program's parameters to a statement of it: ?1..?N, as many as the statement uses (the
// statements of one program share one parameter list, and each uses a prefix of it).
void bind_params(sqlite3_stmt* st, const std::vector<SqlParam>& params);

}  // namespace cramq::datalog
