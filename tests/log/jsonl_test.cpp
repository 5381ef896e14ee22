// JSON Lines: dump -> convert -> dump is the identity; terms keep their kind and every bit; a bad line
// is reported as file:line and leaves no output file.
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "cramq/log/jsonl.h"
#include "event_script.h"
#include "log_test_util.h"

namespace cramq::log::testing {
namespace {

std::string dump_of(const std::string& path) {
  auto r = Reader::open(path);
  EXPECT_TRUE(r.is_ok()) << r.status().to_string();
  if (!r.is_ok()) return {};
  std::ostringstream out;
  auto s = dump_jsonl(**r, out);
  EXPECT_TRUE(s.is_ok());
  return out.str();
}

std::string write_text(const TempDir& dir, const std::string& name, const std::string& text) {
  std::string path = dir.file(name);
  std::ofstream(path) << text;
  return path;
}

TEST(LogJsonl, DumpConvertDumpIsTheIdentity) {
  TempDir dir;
  std::string path = dir.file("a.cramlog");
  EpisodeInfo info;
  info.metadata_json = R"({"name":"demo","scenario":"set-table","seed":7})";
  auto w = Writer::open(test_options(path), info);
  ASSERT_TRUE(w.is_ok());
  EventScript script(**w, 11);
  script.every_type();
  for (int i = 0; i < 500; ++i) script.random_event();
  script.trajectory(50);
  (*w)->event(
      (*w)->term(Term::compound(
          "Weird", {Term::real(std::numeric_limits<double>::quiet_NaN()),
                    Term::real(-std::numeric_limits<double>::infinity()), Term::real(1e300), Term::real(-0.0),
                    Term::integer(INT64_MIN), Term::string("tab\tquote\"uni\u00e9")})),
      77);
  ASSERT_TRUE((*w)->close().is_ok());

  std::string first = dump_of(path);
  std::string jsonl = write_text(dir, "a.jsonl", first);
  auto converted = convert_jsonl_file(jsonl, dir.file("b.cramlog"));
  ASSERT_TRUE(converted.is_ok()) << converted.status().to_string();
  EXPECT_EQ(converted->events, script.expected().size() + 1);
  std::string second = dump_of(dir.file("b.cramlog"));
  EXPECT_EQ(first, second);
  // The converted log is a real log: same events, verified.
  ReadAll a = read_all(path), b = read_all(dir.file("b.cramlog"));
  EXPECT_EQ(b.stats.integrity, Integrity::kComplete);
  EXPECT_EQ(a.stats.events, b.stats.events);
}

TEST(LogJsonl, FirstLineIsTheHeader) {
  TempDir dir;
  std::string path = dir.file("h.cramlog");
  EpisodeInfo info;
  info.metadata_json = R"({"name":"demo"})";
  auto w = Writer::open(test_options(path), info);
  ASSERT_TRUE(w.is_ok());
  (*w)->event((*w)->atom("PickUp"), 5);
  ASSERT_TRUE((*w)->close().is_ok());
  std::string text = dump_of(path);
  std::istringstream lines(text);
  std::string l1, l2;
  std::getline(lines, l1);
  std::getline(lines, l2);
  auto h = nlohmann::json::parse(l1);
  EXPECT_EQ(h["type"], "header");
  EXPECT_EQ(h["uuid"], uuid_to_string((*w)->uuid()));
  EXPECT_EQ(h["metadata"]["name"], "demo");
  EXPECT_EQ(l2, R"({"type":"event","t":5,"event":"PickUp"})");
}

TEST(LogJsonl, TermsKeepTheirKind) {
  using Json = nlohmann::ordered_json;
  Pose p;
  p.position = {1, 2, 3};
  std::vector<Term> terms = {
      Term::atom("Cup1"),
      Term::integer(3),
      Term::real(3.0),
      Term::string("Cup1"),
      Term::designator(4),
      Term::pose(p),
      Term::compound("F", {}),
      Term::compound("Achieve", {Term::compound("ObjectInHand", {Term::atom("Cup1")})})};
  for (const Term& t : terms) {
    Json j = term_to_json(t);
    auto back = term_from_json(Json::parse(j.dump()));
    ASSERT_TRUE(back.is_ok()) << j.dump();
    EXPECT_EQ(*back, t) << j.dump();
    EXPECT_EQ(back->kind(), t.kind()) << j.dump();
  }
  EXPECT_EQ(term_to_json(Term::real(3.0)).dump(), "3.0");
  EXPECT_EQ(term_to_json(terms[7]).dump(),
            R"({"functor":"Achieve","args":[{"functor":"ObjectInHand","args":["Cup1"]}]})");
}

struct BadLine {
  std::string line;
  std::string message;  // a part of the expected message
};

class LogJsonlBadLine : public ::testing::TestWithParam<BadLine> {};

TEST_P(LogJsonlBadLine, IsReportedWithFileAndLineAndNothingIsWritten) {
  TempDir dir;
  std::string text = std::string(R"({"type":"header","format":"1.0","metadata":{}})") + "\n" +
                     R"({"type":"event","t":1,"event":"PickUp"})" + "\n\n" + GetParam().line + "\n" +
                     R"({"type":"event","t":2,"event":"PickUp"})" + "\n";
  std::string in = write_text(dir, "bad.jsonl", text);
  std::string out = dir.file("out.cramlog");
  auto r = convert_jsonl_file(in, out);
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(r.status().message().rfind(in + ":4:", 0), 0u) << r.status().message();
  EXPECT_NE(r.status().message().find(GetParam().message), std::string::npos) << r.status().message();
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(out).parent_path())) {
    EXPECT_EQ(entry.path().extension(), ".jsonl") << "left behind: " << entry.path();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, LogJsonlBadLine,
    ::testing::Values(
        BadLine{"{not json", "not valid JSON"}, BadLine{"[1,2]", "must be a JSON object"},
        BadLine{R"({"type":"teleport","t":1})", "unknown event type \"teleport\""},
        BadLine{R"({"type":"event","event":"X"})", "missing field \"t\""},
        BadLine{R"({"type":"event","t":"soon","event":"X"})", "\"t\" must be an integer"},
        BadLine{R"({"type":"task_status","t":1,"task":1,"status":"Sleeping"})", "\"status\" must be one of"},
        BadLine{R"({"type":"task_end","t":1,"task":1,"outcome":"Active","result":null})", "\"outcome\""},
        BadLine{R"({"type":"task_begin","t":1,"task":-1,"parent":0,"name":"a","goal":null})",
                "\"task\" must be a non-negative integer"},
        BadLine{R"({"type":"event","t":1,"event":{"functor":"F"}})", "\"args\""},
        BadLine{R"({"type":"event","t":1,"event":[1]})", "a term must be"},
        BadLine{R"({"type":"pose","t":1,"frame":"Robot","pose":[1,2,3]})", "7 numbers"},
        BadLine{
            R"({"type":"designator_create","t":1,"designator":1,"designator_type":"ghost","properties":[]})",
            "designator_type"},
        BadLine{R"({"type":"header"})", "first line"}));

// `cramq info` names its count rows by Record alternative index, `cramq dump` by record: one table.
TEST(LogJsonl, RecordTypeNameByIndexIsTheNameOfThatAlternative) {
  EXPECT_STREQ(record_type_name(Record{SymbolDef{}}), "symbol");
  EXPECT_STREQ(record_type_name(Record{TaskBegin{}}), record_type_name(Record(TaskBegin{}).index()));
  EXPECT_STREQ(record_type_name(Record{PoseSample{}}), "pose");
  EXPECT_STREQ(record_type_name(Record{Annotation{}}), record_type_name(std::variant_size_v<Record> - 1));
  EXPECT_STREQ(record_type_name(std::variant_size_v<Record>), "unknown");
}

TEST(LogJsonl, MissingInputIsNotFound) {
  TempDir dir;
  auto r = convert_jsonl_file(dir.file("nope.jsonl"), dir.file("out.cramlog"));
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
}

TEST(LogJsonl, LinesWithoutHeaderMakeALogWithDefaults) {
  TempDir dir;
  std::string in =
      write_text(dir, "nohdr.jsonl",
                 "{\"type\":\"task_begin\",\"t\":1,\"task\":1,\"parent\":0,\"name\":\"go\",\"goal\":"
                 "{\"functor\":\"Achieve\",\"args\":[\"X\"]}}\n"
                 "{\"type\":\"task_end\",\"t\":9,\"task\":1,\"outcome\":\"Done\",\"result\":null}\n");
  auto r = convert_jsonl_file(in, dir.file("o.cramlog"));
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  EXPECT_EQ(r->events, 2u);
  ReadAll got = read_all(dir.file("o.cramlog"));
  ASSERT_EQ(got.events.size(), 2u);
  EXPECT_EQ(got.stats.integrity, Integrity::kComplete);
}

}  // namespace
}  // namespace cramq::log::testing
