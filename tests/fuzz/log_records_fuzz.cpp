// libFuzzer target, record level (issue 14): the input is a list of chunk payloads, `u16 length` then
// that many bytes each; the harness frames them as a valid log (header, chunks numbered 0, 1, ... with
// both CRCs computed), so that the mutations reach the record decoder instead of stopping at a CRC.
// Besides no crash, leak or UB, it checks what the reader promises its callers (the importer above
// all): no event refers to an id it did not define, no pose has a NaN or infinite component, and the
// reader's accounting adds up.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "bytes.h"
#include "cramq/log/format.h"
#include "cramq/log/reader.h"
#include "crc32c.h"
#include "record_codec.h"

namespace {

using namespace cramq;
using namespace cramq::log;

class CountingReporter final : public Reporter {
 public:
  void corruption(std::uint64_t, std::uint64_t, const std::string&) override { ++reports; }
  void truncated(std::uint64_t, const std::string&) override { ++reports; }
  int reports = 0;
};

void append_chunk(std::vector<std::uint8_t>& file, const std::uint8_t* payload, std::size_t n,
                  std::uint64_t seq) {
  std::uint8_t h[format::kChunkHeaderSize] = {};
  std::copy(format::kChunkSync.begin(), format::kChunkSync.end(), h);
  h[format::kChunkTypeOffset] = static_cast<std::uint8_t>(format::ChunkType::kRecords);
  detail::store_u32(h + format::kChunkStoredLengthOffset, static_cast<std::uint32_t>(n));
  detail::store_u32(h + format::kChunkUncompressedLengthOffset, static_cast<std::uint32_t>(n));
  // The record count is left to the framing walk: count varint pairs as the writer would have.
  detail::ByteReader r(payload, n);
  std::uint32_t records = 0;
  detail::RecordFrame frame;
  while (r.remaining() > 0 && detail::read_record_frame(r, frame)) ++records;
  detail::store_u32(h + format::kChunkRecordCountOffset, records);
  detail::store_u64(h + format::kChunkSequenceOffset, seq);
  detail::store_u32(h + format::kChunkPayloadCrcOffset, detail::crc32c(payload, n));
  detail::store_u32(h + format::kChunkHeaderCrcOffset, detail::crc32c(h, format::kChunkHeaderCrcOffset));
  file.insert(file.end(), h, h + sizeof h);
  file.insert(file.end(), payload, payload + n);
}

bool finite(const Pose& p) {
  return p.position.allFinite() && p.orientation.coeffs().allFinite();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> file(format::kHeaderFixedSize);
  std::copy(format::kFileMagic.begin(), format::kFileMagic.end(), file.begin());
  detail::store_u16(&file[format::kHeaderMajorOffset], format::kMajorVersion);
  const char meta[] = "{}";
  detail::store_u32(&file[format::kHeaderMetadataLengthOffset], 2);
  file.insert(file.end(), meta, meta + 2);
  std::uint8_t crc[4];
  detail::store_u32(crc, detail::crc32c(file.data(), file.size()));
  file.insert(file.end(), crc, crc + 4);
  std::uint64_t seq = 0;
  for (std::size_t i = 0; i + 2 <= size;) {
    std::size_t n = std::min<std::size_t>(detail::load_u16(data + i), size - i - 2);
    append_chunk(file, data + i + 2, n, seq++);
    i += 2 + n;
  }

  CountingReporter reporter;
  auto reader = Reader::open_bytes(std::move(file), &reporter);
  if (!reader.is_ok()) std::abort();  // the header is always valid
  Reader& rd = **reader;
  Record record;
  std::uint64_t yielded = 0;
  auto term_ok = [&](TermId id) { return rd.term_def(id) != nullptr; };
  auto term_or_none = [&](TermId id) { return id == kNoTerm || term_ok(id); };
  for (;;) {
    auto more = rd.next(record);
    if (!more.is_ok()) std::abort();  // memory bytes never fail to read
    if (!*more) break;
    ++yielded;
    bool ok = true;
    if (auto* d = std::get_if<TermDef>(&record)) {
      (void)rd.term(d->id).to_string();
      ok = d->kind != TermKind::kPose || finite(d->pose);
    } else if (auto* p = std::get_if<PoseSample>(&record)) {
      ok = finite(p->pose);
    } else if (auto* f = std::get_if<FluentChange>(&record)) {
      ok = term_ok(f->value);
    } else if (auto* t = std::get_if<TaskBegin>(&record)) {
      ok = term_or_none(t->goal);
    } else if (auto* e = std::get_if<TaskEnd>(&record)) {
      ok = term_or_none(e->result);
    } else if (auto* c = std::get_if<DesignatorCreate>(&record)) {
      for (TermId id : c->properties) ok = ok && term_ok(id);
    } else if (auto* fl = std::get_if<Failure>(&record)) {
      for (const FailureAttribute& a : fl->attributes) ok = ok && term_ok(a.value);
    } else if (auto* o = std::get_if<OccasionBegin>(&record)) {
      ok = term_ok(o->occasion);
    } else if (auto* ev = std::get_if<EventOccurred>(&record)) {
      ok = term_ok(ev->event);
    }
    if (!ok) std::abort();
  }
  const ReadStats& s = rd.stats();
  if (s.records != yielded) std::abort();
  if (s.integrity == Integrity::kComplete && reporter.reports != 0) std::abort();
  if (s.integrity != Integrity::kComplete && reporter.reports == 0) std::abort();
  return 0;
}
