// `cramq timeline EPISODE [-d DB] [-o out.svg|out.html]`: a picture of one episode;
// `cramq timeline --compare A B -o out.html`: two episodes aligned.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "command.h"

namespace cramq::cli {

struct TimelineOptions {
  std::string episode;  // UUID, UUID prefix or name in the database; or a log file / database path
  std::string db;       // default episodes.db
  std::string output;   // .html/.htm: the HTML page; anything else: SVG; empty: SVG on stdout
  int width = 1400;
  std::size_t max_path_points = 1000;
  bool check = false;  // HTML: run the error rules (as `cramq check`) and show this episode's results
  std::vector<std::string> rules;  // extra rule files for check
  bool no_library = false;
  std::vector<std::string> compare;  // --compare A B: the two episodes, each as `episode`
  std::string db_b;                  // with compare: B's database (default: db)
  bool why = false;    // with check: explain each finding (its evidence is highlighted on the page)
  bool quiet = false;  // -q: no "wrote" line
};

int run_timeline(const TimelineOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
