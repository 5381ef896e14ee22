// A temporary directory per test, for the test helpers of every component (tests/<component>/...).
// Included as "common/temp_dir.h": cramq_add_test puts tests/ on the include path.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

namespace cramq::testing {

// A fresh, empty directory under the system's temporary directory, named
// `<prefix>-<pid>-<n>-<Suite>.<Test>` (the running test's name; "no-test" outside one) so that tests
// run in parallel never share one and a directory left behind says who left it. Removed with
// everything in it when the object dies. Not copyable: one owner removes it.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "cramq-test") {
    static int counter = 0;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string name =
        info != nullptr ? std::string(info->test_suite_name()) + "." + info->name() : "no-test";
    path_ = std::filesystem::temp_directory_path() /
            (prefix + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" + name);
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }

  // The path of `name` inside the directory (the file is not created).
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace cramq::testing
