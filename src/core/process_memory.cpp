#include "cramq/core/process_memory.h"

#include <cstdint>
#include <cstdlib>  // also defines __GLIBC__, which the test below needs

#if defined(__GLIBC__) && defined(__linux__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace cramq {

#if defined(__GLIBC__) && defined(__linux__)
void prepare_process_heap() {
  constexpr std::size_t kHugeHeap = std::size_t{64} << 20;
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  // A compilation frees a few hundred KB at the top of the heap, and glibc hands anything above
  // 128 KB back to the kernel at once, only to fault it in again for the next query (`cramq repl`
  // and `cramq check` run many; the unmapping also flushes every CPU's TLB).
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(2 * kHugeHeap));
  // Allocations below 32 MB come from the heap, so that they land in the huge-page region; glibc
  // would otherwise map each one above 128 KB on its own, in 4 KB pages.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  // The next growth of the heap reserves 64 MB at once. Forcing it now (an allocation larger than
  // what static initialisation left at the top) lets one madvise cover the region; later growth
  // would be a new mapping without the advice.
  mallopt(M_TOP_PAD, static_cast<int>(kHugeHeap));
  const auto before = reinterpret_cast<std::uintptr_t>(sbrk(0));
  void* volatile probe = std::malloc(std::size_t{1} << 20);
  std::free(probe);
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  if (end < before + kHugeHeap) return;  // the heap did not grow by brk (glibc mapped it elsewhere)
  const std::uintptr_t begin = (before + kHugePage - 1) & ~(kHugePage - 1);  // all of the new heap
  // Advice only: where transparent huge pages are off, this fails and the heap stays in 4 KB pages.
  madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}
#else
void prepare_process_heap() {}
#endif

}  // namespace cramq
