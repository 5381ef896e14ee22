// libFuzzer target: the Reader on arbitrary bytes must never crash, hang, leak or read out of bounds,
// whatever the file says (issue 2). It reads every record, expands every term, and checks the
// reader's own accounting.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "cramq/log/reader.h"

namespace {

class CountingReporter final : public cramq::log::Reporter {
 public:
  void corruption(std::uint64_t, std::uint64_t, const std::string&) override { ++reports; }
  void truncated(std::uint64_t, const std::string&) override { ++reports; }
  int reports = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  CountingReporter reporter;
  auto reader = cramq::log::Reader::open_bytes(std::vector<std::uint8_t>(data, data + size), &reporter);
  if (!reader.is_ok()) return 0;
  cramq::log::Record record;
  std::uint64_t yielded = 0;
  for (;;) {
    auto more = (*reader)->next(record);
    if (!more.is_ok() || !*more) break;
    ++yielded;
    if (auto* def = std::get_if<cramq::log::TermDef>(&record)) {
      (void)(*reader)->term(def->id).to_string();
    }
  }
  const cramq::log::ReadStats& s = (*reader)->stats();
  if (s.records != yielded) std::abort();
  if (s.integrity == cramq::log::Integrity::kComplete && reporter.reports != 0) std::abort();
  if (s.integrity != cramq::log::Integrity::kComplete && reporter.reports == 0) std::abort();
  return 0;
}
