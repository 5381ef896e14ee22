// Black-box tests of `cramq info`, `dump`, `verify` and `convert`: the built binary on real files,
// checking output and exit codes (tools/cramq/exit_codes.h).
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/cli_runner.h"
#include "cramq/log/format.h"
#include "event_script.h"
#include "log_test_util.h"

namespace cramq::log::testing {
namespace {

using cramq::testing::ProcessResult;
using cramq::testing::run_cramq_shell;

std::string make_log(const TempDir& dir, const std::string& name) {
  std::string path = dir.file(name);
  EpisodeInfo info;
  info.metadata_json = R"({"name":"kitchen-demo","scenario":"set-table"})";
  auto w = Writer::open(test_options(path), info);
  EventScript script(**w, 3);
  script.every_type();
  script.trajectory(200);
  EXPECT_TRUE((*w)->close().is_ok());
  return path;
}

TEST(LogCli, InfoShowsEpisodeCountsAndIntegrity) {
  TempDir dir;
  std::string log = make_log(dir, "a.cramlog");
  ProcessResult r = run_cramq_shell("info " + log);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("kitchen-demo"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("set-table"), std::string::npos);
  EXPECT_NE(r.out.find("integrity   complete"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pose"), std::string::npos);
  ProcessResult j = run_cramq_shell("info --json " + log);
  ASSERT_EQ(j.exit_code, 0);
  auto json = nlohmann::json::parse(j.out);
  EXPECT_EQ(json["events"], 14 + 200);
  EXPECT_EQ(json["events_by_type"]["pose"], 1 + 200);
  EXPECT_EQ(json["integrity"], "complete");
  EXPECT_GT(json["compression_ratio"].get<double>(), 0.0);
}

TEST(LogCli, VerifyExitsZeroWhenIntactOneWhenDamagedTwoWhenNotALog) {
  TempDir dir;
  std::string log = make_log(dir, "a.cramlog");
  ProcessResult ok = run_cramq_shell("verify " + log);
  EXPECT_EQ(ok.exit_code, 0);
  EXPECT_NE(ok.out.find("intact"), std::string::npos);

  auto bytes = read_bytes(log);
  std::string damaged = dir.file("damaged.cramlog");
  auto d = bytes;
  d[d.size() / 2] ^= 0x20;
  write_bytes(damaged, d);
  ProcessResult bad = run_cramq_shell("verify " + damaged);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.out.find("damaged"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("byte "), std::string::npos);

  std::string torn = dir.file("torn.cramlog");
  write_bytes(torn, std::vector<std::uint8_t>(bytes.begin(), bytes.end() - 30));
  ProcessResult t = run_cramq_shell("verify " + torn);
  EXPECT_EQ(t.exit_code, 1);
  EXPECT_NE(t.out.find("truncated"), std::string::npos) << t.out;

  std::string text = dir.file("text.cramlog");
  std::ofstream(text) << "hello\n";
  ProcessResult n = run_cramq_shell("verify " + text);
  EXPECT_EQ(n.exit_code, 2);
  EXPECT_NE(n.err.find("not a cramq log"), std::string::npos) << n.err;
  ProcessResult missing = run_cramq_shell("verify " + dir.file("missing.cramlog"));
  EXPECT_EQ(missing.exit_code, 2);
}

TEST(LogCli, DumpConvertDumpIsTheIdentityThroughTheBinary) {
  TempDir dir;
  std::string log = make_log(dir, "a.cramlog");
  ProcessResult d1 = run_cramq_shell("dump " + log);
  ASSERT_EQ(d1.exit_code, 0) << d1.err;
  std::string jsonl = dir.file("a.jsonl");
  std::ofstream(jsonl) << d1.out;
  ProcessResult c = run_cramq_shell("convert " + jsonl + " " + dir.file("b.cramlog"));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  ProcessResult d2 = run_cramq_shell("dump " + dir.file("b.cramlog"));
  ASSERT_EQ(d2.exit_code, 0);
  EXPECT_EQ(d1.out, d2.out);
  EXPECT_EQ(std::count(d1.out.begin(), d1.out.end(), '\n'), 1 + 14 + 200);
}

TEST(LogCli, ConvertRejectsABadLineWithFileAndLineAndWritesNothing) {
  TempDir dir;
  std::string jsonl = dir.file("bad.jsonl");
  std::ofstream(jsonl) << "{\"type\":\"event\",\"t\":1,\"event\":\"X\"}\n{\"type\":\"event\",\"t\":1}\n";
  std::string out = dir.file("out.cramlog");
  ProcessResult c = run_cramq_shell("convert " + jsonl + " " + out);
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_EQ(c.err, "cramq convert: " + jsonl + ":2: missing field \"event\"\n");
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Times at the ends of int64 print as the numbers they are, and so does their span (#14 item 21:
// `inf` for a time at INT64_MAX, `-0.000s` for the overflowing duration).
TEST(LogCli, ExtremeTimesPrintExactlyInInfoAndQuery) {
  TempDir dir;
  std::string jsonl = dir.file("extreme.jsonl");
  std::ofstream(jsonl)
      << "{\"type\":\"header\",\"uuid\":\"12345678-1234-4234-8234-123456789abc\",\"wall_clock_start_ns\":1,"
         "\"metadata\":{\"name\":\"extreme\"}}\n"
         "{\"type\":\"task_begin\",\"t\":-9223372036854775808,\"task\":1,\"parent\":0,\"name\":\"a\","
         "\"goal\":null}\n"
         "{\"type\":\"task_end\",\"t\":9223372036854775807,\"task\":1,\"outcome\":\"Done\",\"result\":null}"
         "\n";
  std::string log = dir.file("extreme.cramlog");
  ProcessResult c = run_cramq_shell("convert " + jsonl + " " + log);
  ASSERT_EQ(c.exit_code, 0) << c.err;

  ProcessResult info = run_cramq_shell("info " + log);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("duration    18446744073.710s\n"), std::string::npos) << info.out;
  ProcessResult info_json = run_cramq_shell("info --json " + log);
  ASSERT_EQ(info_json.exit_code, 0) << info_json.err;
  auto j = nlohmann::json::parse(info_json.out);
  EXPECT_EQ(j["duration_ns"].get<std::uint64_t>(), std::numeric_limits<std::uint64_t>::max());

  ProcessResult q = run_cramq_shell("query " + log + " -e 'TaskEnd(task, t)'");
  ASSERT_EQ(q.exit_code, 0) << q.err;
  EXPECT_NE(q.out.find("9223372036.855s"), std::string::npos) << q.out;
  EXPECT_EQ(q.out.find("inf"), std::string::npos) << q.out;
}

// One line, file:line:column, exit 2 (README, "Exit codes"), and no output file.
TEST(LogCli, ConvertRejectsTaskIdZeroWithItsColumn) {  // #14 item 21
  TempDir dir;
  std::string jsonl = dir.file("zero.jsonl");
  std::ofstream(jsonl) << "{\"type\":\"task_status\",\"t\":5,\"task\":0,\"status\":\"Active\"}\n";
  std::string out = dir.file("zero.cramlog");
  ProcessResult c = run_cramq_shell("convert " + jsonl + " " + out);
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_EQ(c.err, "cramq convert: " + jsonl + ":1:36: \"task\" must not be 0 (0 means none)\n");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(LogCli, DumpOfATruncatedLogWarnsAndPrintsWhatIsIntact) {
  TempDir dir;
  std::string log = make_log(dir, "a.cramlog");
  auto bytes = read_bytes(log);
  std::string torn = dir.file("torn.cramlog");
  write_bytes(torn, std::vector<std::uint8_t>(bytes.begin(), bytes.end() - 10));
  ProcessResult d = run_cramq_shell("dump " + torn);
  EXPECT_EQ(d.exit_code, 0);
  EXPECT_NE(d.err.find("truncated at byte"), std::string::npos) << d.err;
  EXPECT_EQ(std::count(d.out.begin(), d.out.end(), '\n'), 1 + 14 + 200);
}

TEST(LogCli, HelpWorksForEveryLogCommand) {
  TempDir dir;
  for (const char* sub : {"info", "dump", "verify", "convert"}) {
    ProcessResult h = run_cramq_shell(std::string(sub) + " --help");
    EXPECT_EQ(h.exit_code, 0) << sub;
    EXPECT_NE(h.out.find("Usage"), std::string::npos) << sub << ": " << h.out;
  }
}

}  // namespace
}  // namespace cramq::log::testing
