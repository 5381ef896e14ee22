#include "cramq/core/term_key.h"

#include <bit>

namespace cramq {

namespace {

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
}
void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
}
void put_double(std::string& out, double v) {
  put_u64(out, std::bit_cast<std::uint64_t>(v));
}

}  // namespace

std::string atom_key(TermKind kind, std::string_view name) {
  std::string key(1, static_cast<char>(kind));
  key.append(name);
  return key;
}

std::string integer_key(std::int64_t value) {
  std::string key(1, static_cast<char>(TermKind::kInteger));
  put_u64(key, static_cast<std::uint64_t>(value));
  return key;
}

std::string float_key(double value) {
  std::string key(1, static_cast<char>(TermKind::kFloat));
  put_double(key, value);
  return key;
}

std::string compound_key(std::string_view functor, const std::vector<std::int64_t>& args) {
  std::string key(1, static_cast<char>(TermKind::kCompound));
  put_u32(key, static_cast<std::uint32_t>(functor.size()));
  key.append(functor);
  put_u32(key, static_cast<std::uint32_t>(args.size()));
  for (std::int64_t arg : args) put_u64(key, static_cast<std::uint64_t>(arg));
  return key;
}

std::string designator_key(std::int64_t episode, std::uint64_t log_id) {
  std::string key(1, static_cast<char>(TermKind::kDesignator));
  put_u64(key, static_cast<std::uint64_t>(episode));
  put_u64(key, log_id);
  return key;
}

std::string pose_key(const Pose& p) {
  std::string key(1, static_cast<char>(TermKind::kPose));
  for (double v : {p.position.x(), p.position.y(), p.position.z(), p.orientation.w(), p.orientation.x(),
                   p.orientation.y(), p.orientation.z()}) {
    put_double(key, v);
  }
  return key;
}

}  // namespace cramq
