#include "info_command.h"

#include <ctime>
#include <iomanip>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "cramq/core/display_text.h"
#include "cramq/log/inspect.h"
#include "cramq/log/records.h"
#include "exit_codes.h"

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

int run_info(const InfoOptions& options, std::ostream& out, std::ostream& err) {
  auto info = log::inspect_log(options.log);
  if (!info.is_ok()) {
    err << "cramq info: " << info.status().message() << "\n";
    return exit_code_for(info.status());
  }
  const log::LogInfo& i = *info;
  std::uint64_t events = i.stats.events;
  if (options.json) {
    nlohmann::ordered_json j;
    j["file"] = options.log;
    j["uuid"] = log::uuid_to_string(i.header.uuid);
    j["name"] = i.name;
    j["scenario"] = i.scenario;
    j["wall_clock_start_ns"] = i.header.wall_clock_start_ns;
    j["wall_clock_start"] = iso_time(i.header.wall_clock_start_ns);
    j["format"] = std::to_string(i.header.format_major) + "." + std::to_string(i.header.format_minor);
    j["metadata"] = nlohmann::ordered_json::parse(i.header.metadata_json, nullptr, false);
    j["duration_ns"] = i.duration();
    j["first_time_ns"] = i.stats.first_time;
    j["last_time_ns"] = i.stats.last_time;
    j["events"] = events;
    nlohmann::ordered_json counts = nlohmann::ordered_json::object();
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
    nlohmann::ordered_json reports = nlohmann::ordered_json::array();
    for (const log::DamageReport& r : i.reports) {
      reports.push_back({{"kind", r.truncation ? "truncated" : "corruption"},
                         {"offset", r.offset},
                         {"bytes", r.bytes},
                         {"reason", r.reason}});
    }
    j["reports"] = std::move(reports);
    out << j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
    return kExitOk;
  }
  auto row = [&](const std::string& k, const std::string& v) {
    out << std::left << std::setw(12) << k << display_text(v) << "\n";
  };
  row("file", options.log);
  row("episode", log::uuid_to_string(i.header.uuid));
  if (!i.name.empty()) row("name", i.name);
  if (!i.scenario.empty()) row("scenario", i.scenario);
  row("started", iso_time(i.header.wall_clock_start_ns));
  row("format", std::to_string(i.header.format_major) + "." + std::to_string(i.header.format_minor));
  row("duration", format_time(i.duration()));
  row("events", std::to_string(events));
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
  return kExitOk;
}

Command setup_info(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  Command command;
  command.app =
      app.add_subcommand("info", "Show what an episode log holds: episode, counts, chunks, integrity");
  command.app->add_option("log", options->log, "Episode log (.cramlog)")->required();
  command.app->add_flag("--json", options->json, "Print one JSON object instead of text");
  command.run = [options](std::ostream& out, std::ostream& err) { return run_info(*options, out, err); };
  return command;
}

}  // namespace cramq::cli
