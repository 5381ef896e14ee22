// Writes the seed corpus of fuzz_log_records: usage `fuzz_log_records_seeds DIR`. Each seed is the
// chunk payloads of a log written by the Writer (uncompressed), in the fuzzer's input format
// (`u16 length` then the payload, per chunk); the summary chunk is left out.
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "bytes.h"
#include "cramq/log/format.h"
#include "seed_logs.h"

namespace {

using namespace cramq::log;

bool write_payloads(const std::string& log_path, const std::string& out_path) {
  std::ifstream in(log_path, std::ios::binary);
  std::vector<std::uint8_t> b{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (b.size() < format::kHeaderFixedSize) return false;
  std::size_t pos = format::kHeaderFixedSize + detail::load_u32(&b[format::kHeaderMetadataLengthOffset]) +
                    format::kHeaderCrcSize;
  std::vector<std::uint8_t> out;
  while (pos + format::kChunkHeaderSize <= b.size()) {
    std::uint32_t n = detail::load_u32(&b[pos + format::kChunkStoredLengthOffset]);
    if (b[pos + format::kChunkTypeOffset] != static_cast<std::uint8_t>(format::ChunkType::kRecords)) break;
    if (n > 0xFFFF || pos + format::kChunkHeaderSize + n > b.size()) return false;
    out.push_back(static_cast<std::uint8_t>(n));
    out.push_back(static_cast<std::uint8_t>(n >> 8));
    out.insert(out.end(), b.begin() + static_cast<std::ptrdiff_t>(pos + format::kChunkHeaderSize),
               b.begin() + static_cast<std::ptrdiff_t>(pos + format::kChunkHeaderSize + n));
    pos += format::kChunkHeaderSize + n;
  }
  std::ofstream o(out_path, std::ios::binary | std::ios::trunc);
  o.write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
  return static_cast<bool>(o) && !out.empty();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const std::string tmp = dir + "/.seed.cramlog";
  bool ok = fuzz::write_seed(tmp, Compression::kNone, 1, true) && write_payloads(tmp, dir + "/seed-one") &&
            fuzz::write_seed(tmp, Compression::kNone, 3, true) && write_payloads(tmp, dir + "/seed-three");
  std::remove(tmp.c_str());
  return ok ? 0 : 1;
}
