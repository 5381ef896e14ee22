// Black-box tests of `cramq info`, `dump`, `verify` and `convert`: the built binary on real files,
// checking output and exit codes (tools/cramq/exit_codes.h).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cramq/log/format.h"
#include "event_script.h"
#include "log_test_util.h"

namespace cramq::log::testing {
namespace {

struct CliRun {
  int exit = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CliRun cramq(const TempDir& dir, const std::string& args) {
  std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  std::string cmd = std::string(CRAMQ_CLI_PATH) + " " + args + " >" + out + " 2>" + err;
  int status = std::system(cmd.c_str());
  CliRun r;
  r.exit = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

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
  CliRun r = cramq(dir, "info " + log);
  EXPECT_EQ(r.exit, 0) << r.err;
  EXPECT_NE(r.out.find("kitchen-demo"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("set-table"), std::string::npos);
  EXPECT_NE(r.out.find("integrity   complete"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pose"), std::string::npos);
  CliRun j = cramq(dir, "info --json " + log);
  ASSERT_EQ(j.exit, 0);
  auto json = nlohmann::json::parse(j.out);
  EXPECT_EQ(json["events"], 14 + 200);
  EXPECT_EQ(json["events_by_type"]["pose"], 1 + 200);
  EXPECT_EQ(json["integrity"], "complete");
  EXPECT_GT(json["compression_ratio"].get<double>(), 0.0);
}

TEST(LogCli, VerifyExitsZeroWhenIntactOneWhenDamagedTwoWhenNotALog) {
  TempDir dir;
  std::string log = make_log(dir, "a.cramlog");
  CliRun ok = cramq(dir, "verify " + log);
  EXPECT_EQ(ok.exit, 0);
  EXPECT_NE(ok.out.find("intact"), std::string::npos);

  auto bytes = read_bytes(log);
  std::string damaged = dir.file("damaged.cramlog");
  auto d = bytes;
  d[d.size() / 2] ^= 0x20;
  write_bytes(damaged, d);
  CliRun bad = cramq(dir, "verify " + damaged);
  EXPECT_EQ(bad.exit, 1);
  EXPECT_NE(bad.out.find("damaged"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("byte "), std::string::npos);

  std::string torn = dir.file("torn.cramlog");
  write_bytes(torn, std::vector<std::uint8_t>(bytes.begin(), bytes.end() - 30));
  CliRun t = cramq(dir, "verify " + torn);
  EXPECT_EQ(t.exit, 1);
  EXPECT_NE(t.out.find("truncated"), std::string::npos) << t.out;

  std::string text = dir.file("text.cramlog");
  std::ofstream(text) << "hello\n";
  CliRun n = cramq(dir, "verify " + text);
  EXPECT_EQ(n.exit, 2);
  EXPECT_NE(n.err.find("not a cramq log"), std::string::npos) << n.err;
  CliRun missing = cramq(dir, "verify " + dir.file("missing.cramlog"));
  EXPECT_EQ(missing.exit, 2);
}

TEST(LogCli, DumpConvertDumpIsTheIdentityThroughTheBinary) {
  TempDir dir;
  std::string log = make_log(dir, "a.cramlog");
  CliRun d1 = cramq(dir, "dump " + log);
  ASSERT_EQ(d1.exit, 0) << d1.err;
  std::string jsonl = dir.file("a.jsonl");
  std::ofstream(jsonl) << d1.out;
  CliRun c = cramq(dir, "convert " + jsonl + " " + dir.file("b.cramlog"));
  ASSERT_EQ(c.exit, 0) << c.err;
  CliRun d2 = cramq(dir, "dump " + dir.file("b.cramlog"));
  ASSERT_EQ(d2.exit, 0);
  EXPECT_EQ(d1.out, d2.out);
  EXPECT_EQ(std::count(d1.out.begin(), d1.out.end(), '\n'), 1 + 14 + 200);
}

TEST(LogCli, ConvertRejectsABadLineWithFileAndLineAndWritesNothing) {
  TempDir dir;
  std::string jsonl = dir.file("bad.jsonl");
  std::ofstream(jsonl) << "{\"type\":\"event\",\"t\":1,\"event\":\"X\"}\n{\"type\":\"event\",\"t\":1}\n";
  std::string out = dir.file("out.cramlog");
  CliRun c = cramq(dir, "convert " + jsonl + " " + out);
  EXPECT_EQ(c.exit, 2);
  EXPECT_EQ(c.err, "cramq convert: " + jsonl + ":2: missing field \"event\"\n");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(LogCli, DumpOfATruncatedLogWarnsAndPrintsWhatIsIntact) {
  TempDir dir;
  std::string log = make_log(dir, "a.cramlog");
  auto bytes = read_bytes(log);
  std::string torn = dir.file("torn.cramlog");
  write_bytes(torn, std::vector<std::uint8_t>(bytes.begin(), bytes.end() - 10));
  CliRun d = cramq(dir, "dump " + torn);
  EXPECT_EQ(d.exit, 0);
  EXPECT_NE(d.err.find("truncated at byte"), std::string::npos) << d.err;
  EXPECT_EQ(std::count(d.out.begin(), d.out.end(), '\n'), 1 + 14 + 200);
}

TEST(LogCli, HelpWorksForEveryLogCommand) {
  TempDir dir;
  for (const char* sub : {"info", "dump", "verify", "convert"}) {
    CliRun h = cramq(dir, std::string(sub) + " --help");
    EXPECT_EQ(h.exit, 0) << sub;
    EXPECT_NE(h.out.find("Usage"), std::string::npos) << sub << ": " << h.out;
  }
}

}  // namespace
}  // namespace cramq::log::testing
