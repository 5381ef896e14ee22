// Writes a few tiny logs as the seed corpus of fuzz_log_reader: usage `fuzz_log_reader_seeds DIR`.
// Small on purpose (libFuzzer mutates small inputs best): every record type, compressed and not, a
// log without summary, and a log with several chunks.
#include <cstdio>
#include <string>

#include "seed_logs.h"

using cramq::log::Compression;
using cramq::log::fuzz::write_seed;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  std::string dir = argv[1];
  bool ok = write_seed(dir + "/seed-plain.cramlog", Compression::kNone, 1, true) &&
            write_seed(dir + "/seed-zstd.cramlog", Compression::kZstd, 1, true) &&
            write_seed(dir + "/seed-chunks.cramlog", Compression::kNone, 3, true) &&
            write_seed(dir + "/seed-open.cramlog", Compression::kNone, 1, false);
  return ok ? 0 : 1;
}
