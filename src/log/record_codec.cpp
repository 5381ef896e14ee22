#include "record_codec.h"

namespace cramq::log::detail {

void BodyEncoder::pose_bits(const char*, const Pose& pose) {
  const Eigen::Quaterniond& q = pose.orientation;
  for (double v : {pose.position.x(), pose.position.y(), pose.position.z(), q.w(), q.x(), q.y(), q.z()}) {
    w_.f64(v);
  }
}

void encode_term_key(std::vector<std::uint8_t>& out, const TermDef& def) {
  BodyEncoder io(out, nullptr);
  term_key_fields(io, def);
}

namespace {

// The body of one definition, before it is framed: definitions are interned rarely (once per distinct
// symbol or term), so a scratch buffer per thread is cheap enough.
std::vector<std::uint8_t>& definition_scratch() {
  thread_local std::vector<std::uint8_t> scratch;
  scratch.clear();
  return scratch;
}

}  // namespace

void append_symbol_def(std::vector<std::uint8_t>& payload, SymbolId id, std::string_view text) {
  std::vector<std::uint8_t>& body = definition_scratch();
  BodyEncoder io(body, nullptr);
  const struct {
    SymbolId id;
    std::string_view text;
  } def{id, text};
  Layout<SymbolDef>::fields(io, def);
  append_record(payload, format::RecordType::kSymbolDef, body.data(), body.size());
}

void append_term_def(std::vector<std::uint8_t>& payload, TermId id, const std::vector<std::uint8_t>& key) {
  // Layout<TermDef>: the id, then the key (term_key_fields), which the writer encoded to intern on.
  std::vector<std::uint8_t>& body = definition_scratch();
  BodyEncoder io(body, nullptr);
  io.def_id("id", id);
  body.insert(body.end(), key.begin(), key.end());
  append_record(payload, format::RecordType::kTermDef, body.data(), body.size());
}

}  // namespace cramq::log::detail
