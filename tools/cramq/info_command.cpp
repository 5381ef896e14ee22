#include "info_command.h"

#include <algorithm>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "cramq/core/display_text.h"
#include "cramq/log/inspect.h"
#include "cramq/log/records.h"
#include "exit_codes.h"
#include "records.h"

namespace cramq::cli {
namespace {

std::string iso_time(std::int64_t unix_ns) {
  std::time_t secs = static_cast<std::time_t>(unix_ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char ms[16];
  std::snprintf(ms, sizeof ms, ".%03dZ", static_cast<int>((unix_ns / 1'000'000) % 1000));
  return std::string(buf) + ms;
}

}  // namespace

namespace {

Record info_record(const std::string& name, const log::LogInfo& i) {
  Record j;
  j["file"] = name;
  j["uuid"] = log::uuid_to_string(i.header.uuid);
  j["name"] = i.name;
  j["scenario"] = i.scenario;
  j["wall_clock_start_ns"] = i.header.wall_clock_start_ns;
  j["wall_clock_start"] = iso_time(i.header.wall_clock_start_ns);
  j["format"] = std::to_string(i.header.format_major) + "." + std::to_string(i.header.format_minor);
  j["metadata"] = Record::parse(i.header.metadata_json, nullptr, false);
  j["duration_ns"] = i.duration();
  j["first_time_ns"] = i.stats.first_time;
  j["last_time_ns"] = i.stats.last_time;
  j["events"] = i.stats.events;
  Record counts = Record::object();
  for (std::size_t k = 2; k < i.counts.size(); ++k) counts[log::record_type_name(k)] = i.counts[k];
  j["events_by_type"] = std::move(counts);
  j["symbols"] = i.counts[0];
  j["terms"] = i.counts[1];
  j["chunks"] = i.stats.chunks_read;
  j["file_bytes"] = i.stats.file_bytes;
  j["bytes_uncompressed"] = i.stats.bytes_uncompressed;
  j["compression_ratio"] = i.compression_ratio();
  j["integrity"] = log::integrity_name(i.stats.integrity);
  j["has_summary"] = i.stats.has_summary;
  j["events_dropped"] = i.stats.events_dropped;
  j["bytes_dropped"] = i.stats.bytes_dropped;
  Record reports = Record::array();
  for (const log::DamageReport& r : i.reports) {
    reports.push_back({{"kind", r.truncation ? "truncated" : "corruption"},
                       {"offset", r.offset},
                       {"bytes", r.bytes},
                       {"reason", r.reason}});
  }
  j["reports"] = std::move(reports);
  return j;
}

void print_info_table(const std::string& name, const log::LogInfo& i, std::ostream& out) {
  auto row = [&](const std::string& k, const std::string& v) {
    out << std::left << std::setw(12) << k << display_text(v) << "\n";
  };
  row("file", name);
  row("episode", log::uuid_to_string(i.header.uuid));
  if (!i.name.empty()) row("name", i.name);
  if (!i.scenario.empty()) row("scenario", i.scenario);
  row("started", iso_time(i.header.wall_clock_start_ns));
  row("format", std::to_string(i.header.format_major) + "." + std::to_string(i.header.format_minor));
  row("duration", format_duration(i.duration()));
  row("events", std::to_string(i.stats.events));
  for (std::size_t k = 2; k < i.counts.size(); ++k) {
    if (i.counts[k] == 0) continue;
    out << "  " << std::left << std::setw(22) << log::record_type_name(k) << std::right << std::setw(10)
        << i.counts[k] << "\n";
  }
  row("interned", std::to_string(i.counts[0]) + " symbols, " + std::to_string(i.counts[1]) + " terms");
  row("chunks", std::to_string(i.stats.chunks_read));
  std::ostringstream size;
  size << i.stats.file_bytes << " bytes (" << i.stats.bytes_uncompressed << " uncompressed, ratio "
       << std::fixed << std::setprecision(2) << i.compression_ratio() << ")";
  row("size", size.str());
  std::string integrity = log::integrity_name(i.stats.integrity);
  if (i.stats.events_dropped > 0)
    integrity += ", " + std::to_string(i.stats.events_dropped) + " events dropped";
  row("integrity", integrity);
  for (const log::DamageReport& r : i.reports) {
    out << "  " << (r.truncation ? "truncated" : "damaged") << " at byte " << r.offset << ": " << r.reason;
    if (!r.truncation) out << " (" << r.bytes << " bytes skipped)";
    out << "\n";
  }
}

}  // namespace

std::string describe_non_log(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  char head[16] = {};
  file.read(head, sizeof head);
  const std::string bytes(head, static_cast<std::size_t>(file.gcount()));
  if (bytes.rfind(std::string("SQLite format 3\0", 16), 0) == 0) {
    return "an SQLite database, not an episode log (cramq query, check, export read databases)";
  }
  const std::size_t first = bytes.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && bytes[first] == '{') {
    return "JSON (Lines?), not an episode log (cramq convert IN.jsonl OUT.cramlog makes one)";
  }
  if (bytes.empty()) return "an empty file, not an episode log";
  return "";
}

Result<log::LogInfo> inspect_named_log(const std::string& log, std::istream& in) {
  std::unique_ptr<StdinFile> spooled;
  std::string path = log;
  if (log == "-") {
    auto read = StdinFile::read(in);
    if (!read) return read.status();
    spooled = std::move(*read);
    path = spooled->path();
  }
  auto info = log::inspect_log(path);
  if (info.is_ok()) return info;
  const std::string shown = spooled ? "standard input" : log;
  std::string message = spooled ? replace_all(info.status().message(), path, shown) : info.status().message();
  if (info.status().code() == StatusCode::kCorruption) {
    if (const std::string what = describe_non_log(path); !what.empty()) message = shown + ": " + what;
  }
  return Status(info.status().code(), message);
}

int run_info(const InfoOptions& options, std::ostream& out, std::ostream& err) {
  auto format = resolve_record_format(options.records);
  if (!format) {
    err << "cramq info: " << format.status().message() << "\n";
    return kExitBadInput;
  }
  if (options.json_object) format = RecordFormat::kJson;
  int exit = kExitOk;
  std::vector<Record> records;
  std::ostringstream tables;
  for (const std::string& log : options.logs) {
    auto info = inspect_named_log(log, options.in != nullptr ? *options.in : std::cin);
    if (!info.is_ok()) {
      err << "cramq info: " << info.status().message() << "\n";
      exit = std::max(exit, exit_code_for(info.status()));
      continue;
    }
    const std::string name = log == "-" ? "-" : log;
    if (*format == RecordFormat::kTable) {
      if (tables.tellp() > 0) tables << "\n";
      print_info_table(name, *info, tables);
    } else {
      records.push_back(info_record(name, *info));
    }
  }
  Status written = write_output(options.records.output, out, [&](std::ostream& sink) {
    if (*format == RecordFormat::kTable) {
      sink << tables.str();
    } else if (options.json_object && records.size() == 1) {
      sink << records.front().dump(2, ' ', false, Record::error_handler_t::replace) << "\n";
    } else {
      write_records(*format, records, sink);
    }
    return Status::ok();
  });
  if (!written) {
    err << "cramq info: " << written.message() << "\n";
    return kExitFailure;
  }
  return exit;
}

Command setup_info(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  Command command;
  command.app =
      app.add_subcommand("info", "Show what an episode log holds: episode, counts, chunks, integrity");
  command.app->add_option("logs", options->logs, "Episode logs (.cramlog); - reads standard input")
      ->required();
  add_record_output(*command.app, options->records);
  command.app->add_flag("--json", options->json_object, "")->group("");  // the old spelling
  add_verbosity(*command.app, options->verbosity);
  command.run = [options](std::ostream& out, std::ostream& err) { return run_info(*options, out, err); };
  return command;
}

}  // namespace cramq::cli
