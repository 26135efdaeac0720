// Output files that are either complete or absent: every writer of the io layer (poses, JSON,
// CSV, reports, PNGs, plots, overlays) goes through these helpers, so a full disk, an
// unwritable folder or a crash never leaves a half-written file under the final name.
//
// A regular file is written to a hidden temporary name in the same folder
// (".NAME.tmp-PID-N.EXT", the extension kept) and renamed over the final name once every byte
// is written and the file closed without error; on failure the temporary file is removed. A
// path that exists and is not a regular file or folder (/dev/stdout, /dev/null, /dev/full, a
// pipe) is written in place, since it cannot be renamed over.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace mbtrack {

/// Writes `bytes` to `path` atomically (see above). Throws std::runtime_error naming the file
/// and the system's reason (e.g. "No space left on device") on failure. Thread-safe for
/// different paths.
void WriteFileAtomically(const std::string& path, std::string_view bytes);

/// A fresh hidden temporary name beside `path`, ".NAME.tmp-PID-N.EXT", for writers that open
/// files themselves (a video encoder) and rename on success.
std::string TemporaryPathFor(const std::string& path);

/// Writes `text` to `path` atomically; throws std::runtime_error naming the file on failure.
void WriteTextFile(const std::string& path, const std::string& text);

/// PNG bytes of an encoded image, written atomically: `encoded` as produced by cv::imencode.
inline void WritePngBytes(const std::string& path, const std::vector<std::uint8_t>& encoded) {
  WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

/// A file written piece by piece (e.g. one JSON line per tracked frame) that appears under its
/// final name only on Commit(). Each Append() is flushed to the temporary file, so a killed run
/// leaves its finished pieces in ".NAME.tmp-PID-N.EXT" beside the final name. Destroyed without
/// Commit() (an error stopped the run), it removes the temporary file. Not thread-safe.
class AtomicFileWriter {
 public:
  /// Opens the temporary file; throws std::runtime_error naming `path` if it cannot.
  explicit AtomicFileWriter(const std::string& path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  /// Appends and flushes; throws std::runtime_error naming the final path on failure.
  void Append(std::string_view bytes);
  /// Closes and renames to the final name; throws std::runtime_error naming it on failure.
  /// Append() and Commit() may not be called after.
  void Commit();
  const std::string& path() const { return path_; }
  /// The name written to until Commit() (the final path itself for a special file).
  const std::string& temporary_path() const { return temporary_path_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::string path_;
  std::string temporary_path_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  bool committed_ = false;
};

}  // namespace mbtrack
