// cramq_median(x): the median of a group's non-NULL values as an SQLite aggregate (the middle value,
// or the mean of the two middle values of an even count; NULL for an empty group). SQLite has no
// median, and "much slower than the others" in the standard library is measured against it.
#pragma once

#include <sqlite3.h>

#include "cramq/core/status.h"

namespace cramq::datalog {

Status register_median_aggregate(sqlite3* db);

}  // namespace cramq::datalog
