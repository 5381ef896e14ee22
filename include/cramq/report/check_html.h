// `cramq check --html DIR`: the check results as pages for people, one timeline page per episode
// (render_timeline_html with that episode's results) and an index linking them.
#pragma once

#include <string>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/report/check.h"
#include "cramq/report/timeline.h"

namespace cramq::store {
class Database;
}

namespace cramq::report {

// The file name of an episode's page in the directory: the name with every character other than
// [A-Za-z0-9_-] replaced by '_' ("episode" when empty), '-', the UUID's first 8 characters, ".html".
std::string check_page_name(const std::string& episode_name, const std::string& episode_uuid);

// One check case as the timeline page shows it: each finding's answer with its time ("(accepted) "
// before an accepted one), its evidence and its proof.
TimelineCheck timeline_check(const CheckCase& c);

// Writes, into `dir` (created with its parents when missing; existing pages are overwritten), one page
// per episode of every database in `databases` (the databases `report` was run on, in the same order)
// and `index.html`: one table row per episode, in database order then episode id, with a link to its
// page and its counts of new and accepted findings. Loads one episode at a time, so memory does not
// grow with the number of episodes. The handles are only read and stay the caller's.
// Errors: IOError naming the path that could not be created or written; the database's errors.
Status write_check_html(const std::string& dir, const std::vector<store::Database*>& databases,
                        const CheckReport& report);

}  // namespace cramq::report
