#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace usar::testing {

/// A scratch directory for the running test: <system temp>/<prefix>_<pid>_<test name>, so tests
/// run in parallel never share one. It starts empty (kEmpty) or absent (kAbsent: for code that
/// must create it), and is removed with everything in it when this goes out of scope.
class TempDir {
 public:
  enum class Start { kEmpty, kAbsent };

  explicit TempDir(const std::string& prefix, Start start = Start::kEmpty)
      : path_(std::filesystem::temp_directory_path() /
              (prefix + "_" + std::to_string(::getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::filesystem::remove_all(path_);
    if (start == Start::kEmpty) std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;  // never throws from a destructor; a leftover directory is harmless
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  operator const std::filesystem::path&() const { return path_; }
  /// A path inside the directory.
  std::filesystem::path operator/(const std::filesystem::path& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace usar::testing
