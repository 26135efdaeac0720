#include "mbtrack/io/file_output.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace mbtrack {
namespace {

namespace fs = std::filesystem;

std::string Reason(int error) { return error != 0 ? std::string(": ") + std::strerror(error) : std::string(); }

// A path that exists and is neither a regular file nor a folder: written in place.
bool IsSpecial(const std::string& path) {
  std::error_code ec;
  const fs::file_status s = fs::status(path, ec);
  return !ec && fs::exists(s) && !fs::is_regular_file(s) && !fs::is_directory(s);
}

void CheckNotFolder(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw std::runtime_error(path + ": cannot write: is a folder");
}

}  // namespace

// Hidden (sequence folders ignore dot files), unique per process and call, and with the
// extension kept for tools that look at it.
std::string TemporaryPathFor(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path p(path);
  // Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on "." + std::string.
  std::string name(1, '.');
  name += p.stem().string();
  name += ".tmp-";
  name += std::to_string(getpid());
  name += '-';
  name += std::to_string(counter.fetch_add(1));
  name += p.extension().string();
  return (p.parent_path() / name).string();
}

AtomicFileWriter::AtomicFileWriter(const std::string& path) : path_(path) {
  CheckNotFolder(path);
  temporary_path_ = IsSpecial(path) ? path : TemporaryPathFor(path);
  errno = 0;
  file_.reset(std::fopen(temporary_path_.c_str(), "wb"));
  if (!file_) {
    const int error = errno;
    const fs::path folder = fs::path(path).parent_path();
    std::error_code ec;
    if (!folder.empty() && !fs::is_directory(folder, ec)) {
      throw std::runtime_error(path + ": cannot write: no such folder " + folder.string());
    }
    throw std::runtime_error(path + ": cannot write" + Reason(error));
  }
}

AtomicFileWriter::~AtomicFileWriter() {
  if (committed_ || temporary_path_ == path_) return;
  file_.reset();
  std::error_code ec;
  fs::remove(temporary_path_, ec);  // best effort: a destructor does not throw
}

void AtomicFileWriter::Append(std::string_view bytes) {
  if (!file_) throw std::logic_error(path_ + ": Append after Commit");
  errno = 0;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_.get()) != bytes.size() || std::fflush(file_.get()) != 0) {
    throw std::runtime_error(path_ + ": write failed" + Reason(errno));
  }
}

void AtomicFileWriter::Commit() {
  if (!file_) throw std::logic_error(path_ + ": Commit twice");
  errno = 0;
  const bool flushed = std::fflush(file_.get()) == 0;
  const int flush_error = errno;
  const bool closed = std::fclose(file_.release()) == 0;
  if (!flushed || !closed)
    throw std::runtime_error(path_ + ": write failed" + Reason(flush_error ? flush_error : errno));
  if (temporary_path_ != path_) {
    std::error_code ec;
    fs::rename(temporary_path_, path_, ec);
    if (ec) throw std::runtime_error(path_ + ": cannot replace: " + ec.message());
  }
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, std::string_view bytes) {
  AtomicFileWriter writer(path);
  writer.Append(bytes);
  writer.Commit();
}

void WriteTextFile(const std::string& path, const std::string& text) { WriteFileAtomically(path, text); }

}  // namespace mbtrack
