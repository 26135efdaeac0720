// `mbtrack track --manifest LIST --out DIR [--shard I/N] [--resume]`: every sequence of a dataset
// manifest (io/manifest.h) tracked with the same settings, each into its own folder:
//   DIR/<name>/poses.jsonl   the poses, as `mbtrack track` writes them
//   DIR/<name>/report.txt    the lines `mbtrack track` prints, then `settings:`; written last
//   DIR/<name>/<overlay>     with --overlay NAME
// All written atomically (io/file_output.h), so a sequence is finished exactly when its report
// exists. While a sequence is tracked its folder is locked (flock on DIR/<name>/.mbtrack.lock),
// so a second run given the same sequence leaves it alone. A sequence that fails (a missing folder, a corrupt camera)
// is reported and the others go on. With --resume, a sequence whose report records the same settings is skipped; one
// recorded with other settings fails (its outputs are not overwritten silently).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "mbtrack/io/manifest.h"

namespace mbtrack {

struct ManifestTrackOptions {
  std::string manifest_path;
  std::string out_dir;
  std::string overlay_name;  // optional: each sequence's overlay as DIR/<name>/<overlay_name>
  Shard shard;
  bool resume = false;
  /// The options that shape the results (not where they go, nor the thread count): recorded in
  /// each report, compared on --resume.
  std::string settings;
};

/// Tracks one sequence: `input` into `poses` (and `overlay` when not empty); returns the report
/// lines. Throws std::exception with a message naming the problem.
using SequenceTrackJob =
    std::function<std::string(const std::string& input, const std::string& poses, const std::string& overlay)>;

enum class ManifestOutcome { kTracked, kSkipped, kFailed };
/// "tracked", "skipped", "failed".
const char* ManifestOutcomeName(ManifestOutcome outcome);

struct ManifestRow {
  std::string name;
  std::string input;
  ManifestOutcome outcome = ManifestOutcome::kFailed;
  std::string report;  // tracked or skipped: the sequence's report
  std::string error;   // failed: why
  double seconds = 0;  // tracked: the run's wall time
};

/// One row per manifest entry of the shard, in manifest order.
struct ManifestSummary {
  int manifest_entries = 0;
  std::vector<ManifestRow> rows;
  int Count(ManifestOutcome outcome) const;
};

/// Runs the shard's entries in order; `progress(row, done, total)` after each. Throws
/// std::runtime_error only for a bad manifest or an output folder that cannot be made; every
/// per-sequence problem is a failed row.
ManifestSummary RunManifestTrack(const ManifestTrackOptions& options, const SequenceTrackJob& job,
                                 const std::function<void(const ManifestRow&, int, int)>& progress = nullptr);

/// The value of `key: value` in a report, or empty.
std::string ReportValue(const std::string& report, const std::string& key);

/// The summary table (one line per sequence: status, frames, lost, frames per second, error)
/// and the totals as `key: value` lines.
std::string FormatManifestSummary(const ManifestSummary& summary);

}  // namespace mbtrack
