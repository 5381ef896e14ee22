// The record codec (src/log/record_codec.h): what a layout encodes, the same layout decodes, for every
// record type; and the decoder's verdicts (malformed, unknown ids) that the reader acts on.
#include "record_codec.h"

#include <gtest/gtest.h>

#include <vector>

namespace cramq::log::testing {
namespace {

using detail::Decoded;

struct AllKnown {
  bool symbol_ok(SymbolId id) const { return id != 0 && id != unknown; }
  bool term_ok(TermId id) const { return id != 0 && id != unknown; }
  std::uint32_t unknown = 999;
};

Pose some_pose() {
  Pose p;
  p.position = {1.5, -2.25, 0.125};
  p.orientation = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  return p;
}

template <typename T>
std::vector<std::uint8_t> encode(const T& record) {
  std::vector<std::uint8_t> out;
  if constexpr (detail::kIsEvent<T>) {
    detail::PoseHistories poses;
    detail::encode_event<T>(out, record.t, poses, record);
  } else if constexpr (std::is_same_v<T, TermDef>) {
    std::vector<std::uint8_t> key;
    detail::encode_term_key(key, record);
    detail::append_term_def(out, record.id, key);
    out.erase(out.begin(), out.begin() + 2);  // the frame: type and (one-byte) length
  } else {
    detail::append_symbol_def(out, record.id, record.text);
    out.erase(out.begin(), out.begin() + 2);
  }
  return out;
}

template <typename T>
Decoded decode(const std::vector<std::uint8_t>& body, T& out, const AllKnown& tables = {}) {
  detail::ByteReader r(body.data(), body.size());
  detail::PoseHistories poses;
  TimeNs prev = 0;
  return detail::decode_record(r, tables, poses, prev, out);
}

// Decoding what was encoded and encoding it again gives the same bytes, for every field of T.
template <typename T>
void expect_round_trip(const T& record) {
  SCOPED_TRACE(record_type_name(detail::kRecordIndex<T>));
  std::vector<std::uint8_t> body = encode(record);
  T back{};
  ASSERT_EQ(decode(body, back), Decoded::kOk);
  EXPECT_EQ(encode(back), body);
}

TEST(RecordCodec, EveryRecordTypeDecodesWhatItsLayoutEncodes) {
  expect_round_trip(SymbolDef{7, "navigate"});
  for (TermKind kind : {TermKind::kAtom, TermKind::kInteger, TermKind::kFloat, TermKind::kString,
                        TermKind::kCompound, TermKind::kDesignator, TermKind::kPose}) {
    TermDef d{};
    d.id = 12;
    d.kind = kind;
    d.symbol = 3;
    d.int_value = -42;
    d.float_value = 2.5;
    d.text = "a text";
    d.args = {1, 2, 5};
    d.pose = some_pose();
    expect_round_trip(d);
  }
  expect_round_trip(TaskBegin{1, 0, 2, 3, 100});
  expect_round_trip(TaskStatusChange{1, TaskStatus::kActive, -5});
  expect_round_trip(TaskEnd{1, TaskStatus::kFailed, 0, 200});
  expect_round_trip(Failure{4, 1, 5, {{6, 7}, {8, 9}}, 150});
  expect_round_trip(FluentChange{2, 3, 1});
  expect_round_trip(DesignatorCreate{3, DesignatorType::kLocation, {4, 5}, 7});
  expect_round_trip(DesignatorProperty{3, 4, true, 8});
  expect_round_trip(DesignatorEquate{5, 3, 9});
  expect_round_trip(DesignatorResolve{3, 4, 10});
  expect_round_trip(OccasionBegin{4, 11});
  expect_round_trip(OccasionEnd{4, 12});
  expect_round_trip(EventOccurred{4, 13});
  expect_round_trip(PoseSample{2, 14, some_pose()});
  expect_round_trip(Annotation{2, "note", 15});
}

TEST(RecordCodec, ValuesOutOfRangeAreMalformed) {
  std::vector<std::uint8_t> status = encode(TaskStatusChange{1, TaskStatus::kDone, 0});
  status.back() = 0;  // status byte 0
  TaskStatusChange s{};
  EXPECT_EQ(decode(status, s), Decoded::kMalformed);

  std::vector<std::uint8_t> create = encode(DesignatorCreate{3, DesignatorType::kObject, {}, 0});
  create[2] = 4;  // after dt and id: designator type 4
  DesignatorCreate c{};
  EXPECT_EQ(decode(create, c), Decoded::kMalformed);

  TermDef bad_kind{};
  bad_kind.id = 1;
  bad_kind.kind = static_cast<TermKind>(99);
  TermDef d{};
  EXPECT_EQ(decode(encode(bad_kind), d), Decoded::kMalformed);

  std::vector<std::uint8_t> cut = encode(TaskBegin{1, 0, 2, 3, 100});
  cut.pop_back();
  TaskBegin b{};
  EXPECT_EQ(decode(cut, b), Decoded::kMalformed);
}

TEST(RecordCodec, UnknownIdsAreReportedNotMalformed) {
  AllKnown tables;
  FluentChange f{};
  EXPECT_EQ(decode(encode(FluentChange{2, tables.unknown, 1}), f, tables), Decoded::kUnknownIds);
  TaskBegin b{};
  EXPECT_EQ(decode(encode(TaskBegin{1, 0, 2, kNoTerm, 1}), b, tables), Decoded::kOk);  // goal may be 0
  FluentChange none{};
  EXPECT_EQ(decode(encode(FluentChange{2, kNoTerm, 1}), none, tables), Decoded::kUnknownIds);
}

}  // namespace
}  // namespace cramq::log::testing
