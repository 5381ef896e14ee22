// libFuzzer target (issue 20 item 1): the pose block decoder on arbitrary bytes, as a damaged or
// foreign database file would hand it a `pose_blocks` row. The input is the row: one byte of sample
// count, 8 bytes of t_first (little-endian), then `data`. Besides no crash, leak or UB: what decodes
// encodes back to bytes that decode to the same samples (zeros as 0.0), and the encoder's size
// prediction (what the importer cuts blocks by) is the encoding's size.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "pose_block.h"

namespace {

using cramq::store::PoseBlockSample;

bool same(const std::vector<PoseBlockSample>& a, const std::vector<PoseBlockSample>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].t != b[i].t) return false;
    for (std::size_t k = 0; k < a[i].value.size(); ++k) {
      const double x = a[i].value[k] == 0.0 ? 0.0 : a[i].value[k];
      if (std::bit_cast<std::uint64_t>(x) != std::bit_cast<std::uint64_t>(b[i].value[k])) return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 9) return 0;
  const std::int64_t count = data[0];
  std::int64_t t_first = 0;
  std::memcpy(&t_first, data + 1, 8);
  const std::string_view bytes(reinterpret_cast<const char*>(data + 9), size - 9);
  std::vector<PoseBlockSample> decoded;
  if (!cramq::store::decode_pose_block(bytes, count, t_first, decoded)) return 0;
  std::string encoded;
  cramq::store::encode_pose_block(decoded, encoded);
  std::size_t predicted = 1;
  for (std::size_t i = 0; i < decoded.size(); ++i)
    predicted += cramq::store::encoded_pose_size(i ? &decoded[i - 1] : nullptr, decoded[i]);
  if (predicted != encoded.size()) std::abort();
  std::vector<PoseBlockSample> again;
  if (!cramq::store::decode_pose_block(encoded, count, t_first, again) || !same(decoded, again)) std::abort();
  return 0;
}
