// write_check_html: a timeline page per episode with its check results, and an index of them.
#include "cramq/report/check_html.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <system_error>

#include "cramq/core/time.h"
#include "cramq/report/episode.h"
#include "cramq/report/timeline.h"
#include "xml_text.h"

namespace cramq::report {
namespace {

Status write_text(const std::string& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file << text;
  file.close();
  if (!file) return Status::io_error(path + ": cannot write");
  return Status::ok();
}

constexpr const char* kIndexHead =
    "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>cramq check</title><style>"
    "body{font-family:Arial,sans-serif;margin:16px}td,th{border:1px solid #ccc;padding:4px 8px}"
    "table{border-collapse:collapse}.fail{color:#d62728}</style></head><body><h1>cramq check</h1>"
    "<table><tr><th>episode</th><th>new findings</th><th>accepted</th><th>log</th></tr>\n";

}  // namespace

TimelineCheck timeline_check(const CheckCase& c) {
  TimelineCheck tc{c.rule, {}};
  for (const Finding& f : c.findings) {
    TimelineFinding tf;
    tf.text =
        (f.accepted ? "(accepted) " : "") + f.answer + (f.t >= 0 ? " at " + format_time(f.t) : std::string());
    tf.t = f.t;
    tf.accepted = f.accepted;
    tf.tasks = f.tasks;
    tf.failures = f.failures;
    tf.times = f.times;
    tf.why = f.why;
    tc.findings.push_back(std::move(tf));
  }
  return tc;
}

std::string check_page_name(const std::string& episode_name, const std::string& episode_uuid) {
  std::string out;
  for (char c : episode_name) {
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  }
  if (out.empty()) out = "episode";
  return out + "-" + episode_uuid.substr(0, 8) + ".html";
}

Status write_check_html(const std::string& dir, const std::vector<store::Database*>& databases,
                        const CheckReport& report) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::io_error(dir + ": " + ec.message());
  std::map<std::string, std::vector<const CheckCase*>> cases;  // by episode UUID
  for (const CheckCase& c : report.cases) cases[c.episode_uuid].push_back(&c);
  std::map<std::string, const DamagedEpisode*> damaged;  // by episode UUID
  for (const DamagedEpisode& d : report.damaged) damaged.emplace(d.episode_uuid, &d);
  std::string index = kIndexHead;
  for (store::Database* db : databases) {
    auto episodes = list_episodes(*db);
    if (!episodes) return episodes.status();
    for (const EpisodeSummary& e : *episodes) {
      LoadOptions load;
      load.robot_path = true;
      auto data = load_episode(*db, e.id, load);
      if (!data) return data.status();
      std::vector<TimelineCheck> checks;
      std::size_t fresh = 0, accepted = 0;
      for (const CheckCase* c : cases[e.uuid]) {
        checks.push_back(timeline_check(*c));
        for (const Finding& f : c->findings) (f.accepted ? accepted : fresh) += 1;
      }
      const std::string page = check_page_name(e.name, e.uuid);
      CRAMQ_RETURN_IF_ERROR(write_text(dir + "/" + page, render_timeline_html(*data, checks)));
      // The page name needs no escaping in the attribute: it is [A-Za-z0-9_.-] only.
      index += "<tr><td><a href=\"" + page + "\">" + xml_escape(e.name) + "</a></td><td" +
               (fresh > 0 ? " class=\"fail\"" : "") + ">" + std::to_string(fresh) + "</td><td>" +
               std::to_string(accepted) + "</td>";
      auto broken = damaged.find(e.uuid);
      index += broken == damaged.end()
                   ? "<td>complete</td></tr>\n"
                   : "<td class=\"fail\">" + xml_escape(broken->second->summary()) + "</td></tr>\n";
    }
  }
  index += "</table></body></html>\n";
  return write_text(dir + "/index.html", index);
}

}  // namespace cramq::report
