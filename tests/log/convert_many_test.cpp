// `cramq convert -o DIR INPUT...` (#20 item 2): many JSON Lines files and directories in one process,
// each output the same bytes as converting that file alone.
#include <filesystem>
#include <fstream>

#include "common/cli_runner.h"
#include "log_test_util.h"

namespace cramq::log::testing {
namespace {

namespace fs = std::filesystem;
using cramq::testing::ProcessResult;
using cramq::testing::run_cramq;

void dump_to(const std::string& log, const std::string& jsonl) {
  ProcessResult d = run_cramq({"dump", log});
  ASSERT_EQ(d.exit_code, 0) << d.describe();
  std::ofstream(jsonl) << d.out;
}

TEST(ConvertMany, EachOutputIsWhatConvertingItAloneWrites) {  // #20 item 2
  TempDir dir;
  ProcessResult rec =
      run_cramq({"record", "--scenario", "clean-table", "--episodes", "3", "-o", dir.file("rec")});
  ASSERT_EQ(rec.exit_code, 0) << rec.describe();
  fs::create_directories(dir.file("in"));
  fs::create_directories(dir.file("extra"));
  std::vector<std::string> stems;
  for (const auto& e : fs::directory_iterator(dir.file("rec"))) {
    stems.push_back(e.path().stem().string());
    dump_to(e.path().string(), dir.file("in/" + stems.back() + ".jsonl"));
  }
  ProcessResult other = run_cramq({"record", "--scenario", "fetch-cup", "-o", dir.file("fetch.cramlog")});
  ASSERT_EQ(other.exit_code, 0) << other.describe();
  dump_to(dir.file("fetch.cramlog"), dir.file("extra/fetch.jsonl"));
  std::ofstream(dir.file("in/notes.txt")) << "not JSON Lines, not converted\n";

  ProcessResult many =
      run_cramq({"convert", "-o", dir.file("many"), dir.file("in"), dir.file("extra/fetch.jsonl")});
  ASSERT_EQ(many.exit_code, 0) << many.describe();
  EXPECT_NE(many.out.find("4 of 4 converted into " + dir.file("many")), std::string::npos) << many.out;
  stems.push_back("fetch");
  for (const std::string& stem : stems) {
    SCOPED_TRACE(stem);
    const std::string in =
        stem == "fetch" ? dir.file("extra/fetch.jsonl") : dir.file("in/" + stem + ".jsonl");
    const std::string alone = dir.file(stem + ".alone.cramlog");
    ProcessResult c = run_cramq({"convert", in, alone});
    ASSERT_EQ(c.exit_code, 0) << c.describe();
    const std::vector<std::uint8_t> bytes = read_bytes(dir.file("many/" + stem + ".cramlog"));
    ASSERT_FALSE(bytes.empty());
    EXPECT_TRUE(bytes == read_bytes(alone));
    // And the answer: the log holds what the JSON Lines said.
    ProcessResult back = run_cramq({"dump", dir.file("many/" + stem + ".cramlog")});
    std::ifstream original(in);
    EXPECT_EQ(back.out, std::string(std::istreambuf_iterator<char>(original), {}));
  }
  EXPECT_FALSE(fs::exists(dir.file("many/notes.cramlog")));
}

TEST(ConvertMany, ABadInputIsReportedAndTheOthersAreConverted) {  // #20 item 2
  TempDir dir;
  fs::create_directories(dir.file("in"));
  std::ofstream(dir.file("in/a.jsonl")) << "{\"type\":\"event\",\"t\":1,\"event\":\"X\"}\n";
  std::ofstream(dir.file("in/b.jsonl"))
      << "{\"type\":\"event\",\"t\":1,\"event\":\"X\"}\n{\"type\":\"event\",\"t\":1}\n";
  std::ofstream(dir.file("in/c.jsonl")) << "{\"type\":\"event\",\"t\":2,\"event\":\"Y\"}\n";
  ProcessResult r = run_cramq({"convert", "-o", dir.file("out"), dir.file("in"), dir.file("missing.jsonl")});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_NE(r.err.find("cramq convert: " + dir.file("in/b.jsonl") + ":2: missing field \"event\"\n"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("missing.jsonl: no such file or directory"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir.file("out/a.cramlog")));
  EXPECT_FALSE(fs::exists(dir.file("out/b.cramlog")));
  EXPECT_TRUE(fs::exists(dir.file("out/c.cramlog")));
  EXPECT_NE(r.out.find("2 of 3 converted"), std::string::npos) << r.out;
}

TEST(ConvertMany, TwoInputsOfOneNameWriteNothing) {  // #20 item 2
  TempDir dir;
  fs::create_directories(dir.file("a"));
  fs::create_directories(dir.file("b"));
  std::ofstream(dir.file("a/x.jsonl")) << "{\"type\":\"event\",\"t\":1,\"event\":\"X\"}\n";
  std::ofstream(dir.file("b/x.jsonl")) << "{\"type\":\"event\",\"t\":1,\"event\":\"X\"}\n";
  ProcessResult r = run_cramq({"convert", "-o", dir.file("out"), dir.file("a"), dir.file("b")});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_NE(r.err.find("would both write " + dir.file("out") + "/x.cramlog"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.file("out/x.cramlog")));
  ProcessResult lone = run_cramq({"convert", dir.file("a/x.jsonl")});
  EXPECT_EQ(lone.exit_code, 2) << lone.describe();
}

}  // namespace
}  // namespace cramq::log::testing
