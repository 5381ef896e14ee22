// libFuzzer target for the Datalog front end: lex, parse, resolve, check and lower any input. No
// crash, no hang, and every input either compiles (to SQL) or gets at least one error diagnostic.
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>

#include "compiler.h"
#include "parser.h"
#include "sql_dialect.h"

namespace {

// Ids for ground terms without a database: every distinct term gets the next id.
class FakeCatalog final : public cramq::datalog::TermCatalog {
 public:
  std::int64_t id(const cramq::datalog::Expr& e) override {
    auto [it, inserted] =
        ids_.try_emplace(cramq::datalog::expr_to_string(e), static_cast<std::int64_t>(ids_.size()) + 1);
    return it->second;
  }
  void mark_stored(const cramq::datalog::Expr& e) override { id(e); }
  bool has_program_terms() const override { return false; }

 private:
  std::map<std::string, std::int64_t> ids_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;  // long inputs only slow the search down
  cramq::datalog::CompileInput input;
  input.main.name = "fuzz.dl";
  input.main.text.assign(reinterpret_cast<const char*>(data), size);
  FakeCatalog catalog;
  auto dialect = cramq::datalog::make_sqlite_dialect();
  auto compilation = cramq::datalog::compile(input, &catalog, dialect.get());
  bool has_error = false;
  for (const auto& d : compilation->diagnostics)
    has_error |= d.severity == cramq::datalog::Diagnostic::Severity::kError;
  if (compilation->ok == has_error) std::abort();  // compiled and failed at once, or neither
  return 0;
}
