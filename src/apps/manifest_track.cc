#include "mbtrack/apps/manifest_track.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "mbtrack/io/file_output.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;

constexpr const char* kReportName = "report.txt";
constexpr const char* kPosesName = "poses.jsonl";

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A killed run leaves its pieces under hidden temporary names (io/file_output.h); a new run of
// the sequence writes new ones, so the old are only litter.
void RemoveTemporaryFiles(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp-") != std::string::npos) fs::remove(e.path(), ec);
  }
}

// An exclusive lock on a sequence's output folder while it is tracked, so two runs that were
// given the same sequence (a requeued task whose first run is still alive, a shard started twice)
// do not write over each other. flock: released by the system when the process ends, killed or not.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& dir) {
    const std::string path = (dir / ".mbtrack.lock").string();
    fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(path + ": cannot open the lock file");
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      close(fd_);
      fd_ = -1;
      throw std::runtime_error(dir.string() + " is being written by another mbtrack run (left alone)");
    }
  }
  ~FolderLock() {
    if (fd_ >= 0) close(fd_);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

ManifestRow RunEntry(const ManifestTrackOptions& o, const ManifestEntry& entry, const SequenceTrackJob& job) {
  ManifestRow row;
  row.name = entry.name;
  row.input = entry.path;
  const fs::path dir = fs::path(o.out_dir) / entry.name;
  const fs::path report_path = dir / kReportName;
  const std::string settings_line = "settings: " + o.settings;
  if (o.resume && fs::exists(report_path)) {
    const std::string report = ReadText(report_path);
    if (ReportValue(report, "settings") == o.settings) {
      row.outcome = ManifestOutcome::kSkipped;
      row.report = report;
      return row;
    }
    row.error = report_path.string() + " was made with other settings (" + ReportValue(report, "settings") +
                "); remove the folder or use another --out";
    return row;
  }
  const auto start = std::chrono::steady_clock::now();
  try {
    if (!fs::is_directory(entry.path)) {
      throw std::runtime_error(entry.path + ": no such sequence folder (manifest line " + std::to_string(entry.line) +
                               ")");
    }
    fs::create_directories(dir);
    const FolderLock lock(dir);
    RemoveTemporaryFiles(dir);
    fs::remove(report_path);  // a rerun without --resume: unfinished until its new report exists
    const std::string overlay = o.overlay_name.empty() ? std::string() : (dir / o.overlay_name).string();
    std::string report = job(entry.path, (dir / kPosesName).string(), overlay);
    if (!report.empty() && report.back() != '\n') report += '\n';
    report += settings_line + "\n";
    WriteTextFile(report_path.string(), report);
    row.outcome = ManifestOutcome::kTracked;
    row.report = std::move(report);
  } catch (const std::exception& e) {
    row.outcome = ManifestOutcome::kFailed;
    row.error = e.what();
  }
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return row;
}

}  // namespace

const char* ManifestOutcomeName(ManifestOutcome outcome) {
  switch (outcome) {
    case ManifestOutcome::kTracked:
      return "tracked";
    case ManifestOutcome::kSkipped:
      return "skipped";
    case ManifestOutcome::kFailed:
      return "failed";
  }
  return "?";
}

int ManifestSummary::Count(ManifestOutcome outcome) const {
  return static_cast<int>(
      std::count_if(rows.begin(), rows.end(), [outcome](const ManifestRow& r) { return r.outcome == outcome; }));
}

std::string ReportValue(const std::string& report, const std::string& key) {
  std::istringstream in(report);
  const std::string prefix = key + ": ";
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
  }
  return {};
}

ManifestSummary RunManifestTrack(const ManifestTrackOptions& o, const SequenceTrackJob& job,
                                 const std::function<void(const ManifestRow&, int, int)>& progress) {
  if (o.out_dir.empty()) throw std::invalid_argument("--manifest needs --out DIR (one folder per sequence)");
  const std::vector<ManifestEntry> entries = ReadManifest(o.manifest_path);
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (!fs::is_directory(o.out_dir)) {
    throw std::runtime_error(o.out_dir + ": cannot make the output folder" + (ec ? ": " + ec.message() : ""));
  }
  ManifestSummary summary;
  summary.manifest_entries = static_cast<int>(entries.size());
  std::vector<const ManifestEntry*> mine;
  for (size_t k = 0; k < entries.size(); ++k) {
    if (o.shard.Contains(static_cast<int>(k))) mine.push_back(&entries[k]);
  }
  for (size_t i = 0; i < mine.size(); ++i) {
    summary.rows.push_back(RunEntry(o, *mine[i], job));
    if (progress) progress(summary.rows.back(), static_cast<int>(i) + 1, static_cast<int>(mine.size()));
  }
  return summary;
}

std::string FormatManifestSummary(const ManifestSummary& s) {
  size_t width = 8;
  for (const ManifestRow& r : s.rows) width = std::max(width, r.name.size());
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-*s  %-7s  %6s  %5s  %7s  %s\n", static_cast<int>(width), "sequence", "status",
                "frames", "lost", "fps", "note");
  out += line;
  int frames = 0, lost = 0;
  for (const ManifestRow& r : s.rows) {
    const std::string f = ReportValue(r.report, "frames"), l = ReportValue(r.report, "lost");
    std::string fps = ReportValue(r.report, "frames_per_second");
    if (fps.empty()) {  // a multi-view report gives seconds per frame
      const std::string spf = ReportValue(r.report, "seconds_per_frame");
      if (!spf.empty() && std::stod(spf) > 0) {
        char b[32];
        std::snprintf(b, sizeof b, "%.1f", 1 / std::stod(spf));
        fps = b;
      }
    }
    frames += f.empty() ? 0 : std::stoi(f);
    lost += l.empty() ? 0 : std::stoi(l);
    const std::string note = r.outcome == ManifestOutcome::kFailed    ? r.error
                             : r.outcome == ManifestOutcome::kSkipped ? "finished before (--resume)"
                                                                      : "";
    std::snprintf(line, sizeof line, "%-*s  %-7s  %6s  %5s  %7s  ", static_cast<int>(width), r.name.c_str(),
                  ManifestOutcomeName(r.outcome), f.empty() ? "-" : f.c_str(), l.empty() ? "-" : l.c_str(),
                  fps.empty() ? "-" : fps.c_str());
    out += line + note + "\n";
  }
  std::snprintf(line, sizeof line,
                "manifest_entries: %d\nshard_sequences: %zu\ntracked: %d\nskipped: %d\nfailed: %d\n"
                "frames: %d\nlost: %d\n",
                s.manifest_entries, s.rows.size(), s.Count(ManifestOutcome::kTracked),
                s.Count(ManifestOutcome::kSkipped), s.Count(ManifestOutcome::kFailed), frames, lost);
  out += line;
  return out;
}

}  // namespace mbtrack
