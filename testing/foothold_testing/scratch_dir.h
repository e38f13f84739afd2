#pragma once
/// @file
/// A private scratch folder for the files a test writes: one per test process, with a unique
/// name (ctest runs the tests of one binary as parallel processes), removed with everything in it
/// when the process exits.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace foothold::testing {

namespace internal {

/// Owns the scratch folder: creates it with mkdtemp under ::testing::TempDir() and removes it
/// recursively when destroyed. Only the process that created the folder removes it, so a forked
/// child that exits does not delete its parent's files.
class ScratchDirOwner {
 public:
  ScratchDirOwner() : owner_pid_(::getpid()) {
    std::string base = ::testing::TempDir();
    if (base.empty()) base = "/tmp/";
    if (base.back() != '/') base += '/';
    std::string pattern = base + "foothold-test-XXXXXX";
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    if (::mkdtemp(buffer.data()) == nullptr) {
      throw std::runtime_error("cannot create a scratch folder from '" + pattern +
                               "': " + std::strerror(errno));
    }
    path_ = std::filesystem::path(buffer.data());
  }
  ~ScratchDirOwner() {
    if (::getpid() != owner_pid_) return;
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDirOwner(const ScratchDirOwner&) = delete;
  ScratchDirOwner& operator=(const ScratchDirOwner&) = delete;

  /// The folder's absolute path.
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  ::pid_t owner_pid_;
};

}  // namespace internal

/// This process's scratch folder: `<::testing::TempDir()>/foothold-test-XXXXXX`, created (mode
/// 0700, unique name from mkdtemp) on the first call and removed with all its contents when the
/// process exits normally. Every call in one process returns the same folder; no two processes
/// share one. A process that crashes leaves its folder behind, which no later run ever reuses.
/// Throws std::runtime_error if the folder cannot be created.
inline const std::filesystem::path& ScratchDir() {
  static const internal::ScratchDirOwner owner;
  return owner.path();
}

/// The path `ScratchDir() / name` as a string, for a file (or a sub-folder) a test creates.
/// Nothing is created at that path; `name` may contain '/' to name something in a sub-folder
/// that the test creates itself.
inline std::string ScratchPath(std::string_view name) {
  return (ScratchDir() / name).string();
}

}  // namespace foothold::testing
