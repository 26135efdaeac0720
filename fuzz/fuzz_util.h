// Shared helpers of the libFuzzer targets (fuzz/README.md): the parsers under test read files,
// so each input is written to a scratch file, and every failure must be an exception whose
// message names that file. Anything else (a crash, a sanitizer report, another exception type,
// a message that does not say which file) aborts, and libFuzzer keeps the input.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

namespace mbtrack::fuzz {

/// A per-process scratch folder (in /dev/shm when it exists: no disk traffic).
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path base =
        std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    std::filesystem::path d = base / ("mbtrack_fuzz_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// Writes the input to `path` (creating its folder).
inline void WriteInput(const std::filesystem::path& path, const std::uint8_t* data, size_t size) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) std::abort();
}

/// Runs `parse`; an exception is fine only if it is a std::exception whose message contains
/// `must_name` (the file), so that the user learns which file is bad.
template <typename F>
void ExpectCleanFailure(const std::string& must_name, F&& parse) {
  try {
    parse();
  } catch (const std::exception& e) {
    const std::string what = e.what();
    if (what.find(must_name) == std::string::npos) {
      std::fprintf(stderr, "error message does not name %s: %s\n", must_name.c_str(), what.c_str());
      std::abort();
    }
  }
}

}  // namespace mbtrack::fuzz
