// prepare_process_heap() must run before the process has allocated much, so this executable has its
// own main that calls it first, as cramq's does.
#include "cramq/core/process_memory.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#if defined(__GLIBC__) && defined(__linux__)
#include <unistd.h>
#endif

// AddressSanitizer replaces malloc: the heap is not glibc's (GCC says so with __SANITIZE_ADDRESS__,
// clang with __has_feature).
#if defined(__SANITIZE_ADDRESS__)
#define CRAMQ_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CRAMQ_TEST_ASAN 1
#endif
#endif

namespace {

#if defined(__GLIBC__) && defined(__linux__) && !defined(CRAMQ_TEST_ASAN)
std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The VmFlags line of the mapping in /proc/self/smaps that contains `address`.
std::string vm_flags_at(std::uintptr_t address) {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t begin = 0, end = 0;
    char dash = 0;
    std::istringstream range(line);
    if (range >> std::hex >> begin >> dash >> end && dash == '-' && line.find(':') > line.find(' ')) {
      inside = begin <= address && address < end;
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      return line;
    }
  }
  return "";
}

TEST(ProcessMemory, TheHeapIsAdvisedForHugePagesAndKeepsLargeAllocations) {
  if (file_text("/sys/kernel/mm/transparent_hugepage/enabled").find("[never]") != std::string::npos ||
      file_text("/sys/kernel/mm/transparent_hugepage/enabled").empty())
    GTEST_SKIP() << "transparent huge pages are off on this machine";
  const auto brk = reinterpret_cast<std::uintptr_t>(sbrk(0));
  EXPECT_NE(vm_flags_at(brk - 1).find(" hg"), std::string::npos) << vm_flags_at(brk - 1);
  // 8 MB is above glibc's default mmap threshold (128 KB): here it comes from the advised heap.
  void* volatile large = std::malloc(std::size_t{8} << 20);
  EXPECT_LT(reinterpret_cast<std::uintptr_t>(large), reinterpret_cast<std::uintptr_t>(sbrk(0)));
  const auto last_byte = reinterpret_cast<std::uintptr_t>(large) + (std::size_t{8} << 20) - 1;
  EXPECT_NE(vm_flags_at(last_byte).find(" hg"), std::string::npos);
  std::free(large);
}
#else
TEST(ProcessMemory, IsHarmlessWhereTheHeapIsNotGlibcs) {
  cramq::prepare_process_heap();  // a second call, under a sanitizer's malloc or another libc
  SUCCEED();
}
#endif

}  // namespace

int main(int argc, char** argv) {
  cramq::prepare_process_heap();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
