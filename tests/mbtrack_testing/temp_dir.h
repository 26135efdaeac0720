// A test binary's own temporary folder: one per process (so parallel ctest runs of the same
// binary never share files), removed when the process ends.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace mbtrack::testing {

inline const std::filesystem::path& ProcessTempDir() {
  static const struct Dir {
    std::filesystem::path path = std::filesystem::temp_directory_path() / ("mbtrack_test_" + std::to_string(getpid()));
    Dir() { std::filesystem::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  } dir;
  return dir.path;
}

/// ProcessTempDir()/name, removed if it exists.
inline std::string TempPath(const std::string& name) {
  const std::filesystem::path p = ProcessTempDir() / name;
  std::filesystem::remove_all(p);
  return p.string();
}

/// ProcessTempDir()/name, empty.
inline std::string FreshDir(const std::string& name) {
  const std::string p = TempPath(name);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace mbtrack::testing
