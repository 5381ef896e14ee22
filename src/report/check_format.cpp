// JUnit XML, JSON, Markdown and baseline renderings of a CheckReport, and reading a baseline file.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cramq/core/text_file.h"
#include "cramq/report/check.h"
#include "xml_text.h"

namespace cramq::report {
namespace {

std::string seconds(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6f", s);
  return buffer;
}

std::string finding_line(const Finding& f) {
  return f.t >= 0 ? f.answer + " at " + format_time(f.t) : f.answer;
}

// Cases grouped by episode (uuid), in report order.
std::vector<std::vector<const CheckCase*>> by_episode(const CheckReport& report) {
  std::vector<std::vector<const CheckCase*>> out;
  std::map<std::string, std::size_t> index;
  for (const CheckCase& c : report.cases) {
    auto [it, fresh] = index.emplace(c.episode_uuid, out.size());
    if (fresh) out.emplace_back();
    out[it->second].push_back(&c);
  }
  return out;
}

std::string md_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|' || c == '*' || c == '_' || c == '`' || c == '<' || c == '>') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

Result<Baseline> read_baseline(const std::string& path) {
  // A directory or a FIFO is refused, not taken for an empty baseline (#14 item 20).
  auto text = read_text_file(path, "baseline file");
  if (!text) return text.status();
  std::istringstream in(std::move(*text));
  Baseline baseline;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::size_t tab = line.find('\t');
    if (tab == std::string::npos) {
      return Status::invalid_argument(path + ":" + std::to_string(number) +
                                      ": expected `<episode name><TAB><finding>`, found no tab");
    }
    baseline.emplace(line.substr(0, tab), line.substr(tab + 1));
  }
  return baseline;
}

std::string format_baseline(const CheckReport& report) {
  std::vector<std::string> lines;
  for (const CheckCase& c : report.cases) {
    for (const Finding& f : c.findings) lines.push_back(c.episode_name + "\t" + f.answer);
  }
  std::sort(lines.begin(), lines.end());
  lines.erase(std::unique(lines.begin(), lines.end()), lines.end());
  std::string out =
      "# cramq check baseline: accepted findings, one per line: <episode name><TAB><finding>.\n"
      "# Findings listed here do not fail `cramq check --baseline`; delete a line to make it fail again.\n";
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

namespace {

// The episode's "log integrity" test case: an <error> (not a failure: the rules could not see the
// whole episode) saying where the log broke and what was salvaged.
void junit_integrity_case(std::ostringstream& s, const DamagedEpisode& d) {
  s << "    <testcase name=\"log integrity\" classname=\"" << xml_escape(d.episode_name) << "\" time=\"0\">\n"
    << "      <error type=\"" << xml_escape(d.integrity) << "\" message=\"" << xml_escape(d.summary())
    << "\">" << xml_escape(d.log_file.empty() ? d.source : d.log_file) << ": " << xml_escape(d.summary())
    << "\nThe error rules ran on the salvaged part only.</error>\n"
    << "    </testcase>\n";
}

}  // namespace

std::string format_junit(const CheckReport& report) {
  std::ostringstream s;
  std::size_t failing = 0;
  for (const CheckCase& c : report.cases) failing += c.new_findings() > 0 ? 1 : 0;
  std::map<std::string, const DamagedEpisode*> damaged;  // by uuid
  for (const DamagedEpisode& d : report.damaged) damaged.emplace(d.episode_uuid, &d);
  const auto groups = by_episode(report);
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s << "<testsuites name=\"cramq check\" tests=\"" << report.cases.size() + report.damaged.size()
    << "\" failures=\"" << failing << "\" errors=\"" << report.damaged.size() << "\" time=\""
    << seconds(report.total_seconds) << "\">\n";
  int id = 0;
  auto suite_head = [&](const std::string& name, const std::string& source, const std::string& log_file,
                        const std::string& uuid, std::size_t tests, std::size_t failures, std::size_t errors,
                        double time) {
    s << "  <testsuite name=\"" << xml_escape(name) << "\" id=\"" << id++ << "\" package=\""
      << xml_escape(source) << "\"";
    if (!log_file.empty()) s << " file=\"" << xml_escape(log_file) << "\"";
    s << " tests=\"" << tests << "\" failures=\"" << failures << "\" errors=\"" << errors
      << "\" skipped=\"0\" time=\"" << seconds(time) << "\">\n";
    s << "    <properties><property name=\"uuid\" value=\"" << xml_escape(uuid) << "\"/></properties>\n";
  };
  for (const auto& cases : groups) {
    std::size_t suite_failing = 0;
    double suite_time = 0;
    for (const CheckCase* c : cases) {
      suite_failing += c->new_findings() > 0 ? 1 : 0;
      suite_time += c->seconds;
    }
    const CheckCase& first = *cases.front();
    auto broken = damaged.find(first.episode_uuid);
    const DamagedEpisode* d = broken == damaged.end() ? nullptr : broken->second;
    suite_head(first.episode_name, first.source, first.log_file, first.episode_uuid,
               cases.size() + (d ? 1 : 0), suite_failing, d ? 1 : 0, suite_time);
    if (d) {
      junit_integrity_case(s, *d);
      damaged.erase(broken);
    }
    for (const CheckCase* c : cases) {
      s << "    <testcase name=\"" << xml_escape(c->rule) << "\" classname=\""
        << xml_escape(first.episode_name) << "\" time=\"" << seconds(c->seconds) << "\"";
      const std::size_t fresh = c->new_findings();
      const std::size_t accepted = c->findings.size() - fresh;
      if (fresh == 0 && accepted == 0) {
        s << "/>\n";
        continue;
      }
      s << ">\n";
      if (fresh > 0) {
        s << "      <failure type=\"" << xml_escape(c->rule) << "\" message=\"" << fresh
          << (fresh == 1 ? " finding: " : " findings: ")
          << xml_escape(finding_line(*std::find_if(c->findings.begin(), c->findings.end(),
                                                   [](const Finding& f) { return !f.accepted; })))
          << "\">";
        for (const Finding& f : c->findings) {
          if (!f.accepted) s << xml_escape(finding_line(f)) << "\n";
        }
        for (const Finding& f : c->findings) {
          if (!f.accepted && !f.why.empty())
            s << "\nwhy " << xml_escape(f.answer) << ":\n" << xml_escape(f.why);
        }
        s << "</failure>\n";
      }
      if (accepted > 0) {
        s << "      <system-out>";
        for (const Finding& f : c->findings) {
          if (f.accepted) s << "accepted by baseline: " << xml_escape(finding_line(f)) << "\n";
        }
        s << "</system-out>\n";
      }
      s << "    </testcase>\n";
    }
    s << "  </testsuite>\n";
  }
  // Damaged episodes that no rule case named (a database without error rules).
  for (const DamagedEpisode& d : report.damaged) {
    if (!damaged.count(d.episode_uuid)) continue;
    suite_head(d.episode_name, d.source, d.log_file, d.episode_uuid, 1, 0, 1, 0.0);
    junit_integrity_case(s, d);
    s << "  </testsuite>\n";
  }
  s << "</testsuites>\n";
  return s.str();
}

std::string format_check_json(const CheckReport& report) {
  nlohmann::json j;
  j["episodes"] = report.episodes;
  j["rules"] = report.rules;
  j["new_findings"] = report.new_findings();
  j["accepted_findings"] = report.accepted_findings();
  j["findings"] = nlohmann::json::array();
  for (const CheckCase& c : report.cases) {
    for (const Finding& f : c.findings) {
      nlohmann::json x = {{"episode", c.episode_name}, {"uuid", c.episode_uuid}, {"source", c.source},
                          {"file", c.log_file},        {"rule", c.rule},         {"answer", f.answer},
                          {"accepted", f.accepted}};
      if (f.t >= 0) {
        x["t_ns"] = f.t;
        x["time"] = format_time(f.t);
      } else {
        x["t_ns"] = nullptr;
      }
      if (!f.why.empty()) x["why"] = f.why;
      j["findings"].push_back(std::move(x));
    }
  }
  j["damaged"] = nlohmann::json::array();
  for (const DamagedEpisode& d : report.damaged) {
    j["damaged"].push_back({{"episode", d.episode_name},
                            {"uuid", d.episode_uuid},
                            {"source", d.source},
                            {"file", d.log_file},
                            {"integrity", d.integrity},
                            {"damage", d.damage},
                            {"events", d.events},
                            {"events_dropped", d.events_dropped},
                            {"bytes_dropped", d.bytes_dropped},
                            {"summary", d.summary()}});
  }
  nlohmann::json timing = {{"total_seconds", report.total_seconds}, {"query_seconds", report.query_seconds}};
  timing["rule_seconds"] = report.rule_seconds;
  timing["rule_shared_seconds"] = report.rule_shared_seconds;
  timing["rules_evaluated_whole"] = report.rules_evaluated_whole;
  j["timing"] = timing;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

namespace {

// `text` with `prefix` before each line (a fenced block inside a list item).
std::string indented(const std::string& text, const std::string& prefix) {
  std::string out;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    out += prefix + text.substr(begin, end - begin) + "\n";
    begin = end + 1;
  }
  return out;
}

}  // namespace

std::string format_check_markdown(const CheckReport& report) {
  std::ostringstream s;
  const std::size_t fresh = report.new_findings();
  s << "## cramq check: " << (fresh == 0 ? "no new findings" : std::to_string(fresh) + " new findings")
    << "\n\n";
  s << report.episodes << " episodes, " << report.rules.size() << " error rules, "
    << report.accepted_findings() << " accepted by the baseline.\n\n";
  if (!report.damaged.empty()) {
    s << ":warning: " << report.damaged.size()
      << (report.damaged.size() == 1 ? " episode's log was" : " episodes' logs were")
      << " not read whole; the rules saw only what was salvaged:\n\n"
      << "| episode | log | integrity |\n|---|---|---|\n";
    for (const DamagedEpisode& d : report.damaged) {
      s << "| " << md_escape(d.episode_name) << " | " << md_escape(d.log_file.empty() ? d.source : d.log_file)
        << " | " << md_escape(d.summary()) << " |\n";
    }
    s << "\n";
  }
  s << "| rule | episodes with new findings | new findings | accepted |\n|---|---:|---:|---:|\n";
  for (const std::string& rule : report.rules) {
    std::size_t episodes = 0, n = 0, accepted = 0;
    for (const CheckCase& c : report.cases) {
      if (c.rule != rule) continue;
      episodes += c.new_findings() > 0 ? 1 : 0;
      n += c.new_findings();
      accepted += c.findings.size() - c.new_findings();
    }
    s << "| " << (n > 0 ? ":x: " : ":white_check_mark: ") << "`" << rule << "` | " << episodes << " | " << n
      << " | " << accepted << " |\n";
  }
  if (fresh > 0) {
    s << "\n### New findings\n\n";
    std::size_t shown = 0;
    constexpr std::size_t kMaxShown = 200;  // a job summary has a size limit; the JSON has everything
    for (const CheckCase& c : report.cases) {
      for (const Finding& f : c.findings) {
        if (f.accepted) continue;
        if (shown++ == kMaxShown) s << "- ... and " << fresh - kMaxShown << " more (see the JSON report)\n";
        if (shown > kMaxShown) continue;
        s << "- **" << md_escape(c.episode_name) << "**: `" << f.answer << "`"
          << (f.t >= 0 ? " at " + format_time(f.t) : std::string()) << "\n";
        if (!f.why.empty())
          s << "  <details><summary>why</summary>\n\n  ```text\n"
            << indented(f.why, "  ") << "  ```\n  </details>\n";
      }
    }
  }
  return s.str();
}

}  // namespace cramq::report
