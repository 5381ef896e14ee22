#include <iostream>
#include <string>
#include <vector>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "cli.h"

int main(int argc, char** argv) {
#ifdef __GLIBC__
  // A compilation frees a few hundred KB at the top of the heap, and glibc hands anything above 128 KB
  // back to the kernel at once, only to fault it in again for the next query: half the fixed cost of
  // a query in `cramq repl` and `cramq check` (2.2 ms -> 0.9 ms for a trivial query; the unmapping
  // flushes the TLBs of every CPU). 64 MB stays with the process instead.
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
  std::vector<std::string> args(argv, argv + argc);
  return cramq::cli::run_cli(args, std::cout, std::cerr);
}
