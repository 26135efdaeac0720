#include "mbtrack/io/manifest.h"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

namespace mbtrack {
namespace {

namespace fs = std::filesystem;

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return {};
  const auto end = s.find_last_not_of(" \t\r\n");
  return s.substr(begin, end - begin + 1);
}

// A positive integer, the whole of `text`.
bool ParsePositive(const std::string& text, int* value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && *value > 0;
}

}  // namespace

std::vector<ManifestEntry> ReadManifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the manifest");
  const fs::path base = fs::path(path).parent_path();
  std::vector<ManifestEntry> entries;
  std::map<std::string, int> line_of_name;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    text = Trim(text);
    if (text.empty() || text[0] == '#') continue;
    ManifestEntry e;
    e.line = line;
    fs::path folder(text);
    if (folder.is_relative()) folder = base / folder;
    e.path = folder.lexically_normal().string();
    // "data/seq_01/" names seq_01: the trailing separator is not a name.
    fs::path trimmed = folder.lexically_normal();
    if (!trimmed.has_filename() && trimmed.has_parent_path()) trimmed = trimmed.parent_path();
    e.name = trimmed.filename().string();
    if (e.name.empty() || e.name == "." || e.name == "..") {
      throw std::runtime_error(path + ":" + std::to_string(line) + ": \"" + text +
                               "\" has no folder name to name its outputs by");
    }
    if (auto [it, fresh] = line_of_name.emplace(e.name, line); !fresh) {
      throw std::runtime_error(path + ":" + std::to_string(line) + ": folder name \"" + e.name + "\" is also on line " +
                               std::to_string(it->second) + " (outputs go to OUT/<name>: rename one of the folders)");
    }
    entries.push_back(std::move(e));
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  if (entries.empty()) throw std::runtime_error(path + ": the manifest lists no sequence folders");
  return entries;
}

Shard ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  if (slash == std::string::npos || !ParsePositive(text.substr(0, slash), &s.index) ||
      !ParsePositive(text.substr(slash + 1), &s.count) || s.index > s.count) {
    throw std::invalid_argument("--shard must be I/N with 1 <= I <= N (e.g. 2/8), got \"" + text + "\"");
  }
  return s;
}

}  // namespace mbtrack
