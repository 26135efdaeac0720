// Dataset manifests: the sequences of a dataset, one folder per line, for `mbtrack track
// --manifest`, and the shards that split them among the tasks of an existing scheduler (a Slurm
// job array, a Kubernetes Indexed Job; docs/datasets.md).
//
// Format: one sequence folder per line (an mbtrack, NYU or multi-view folder); blank lines and
// lines starting with '#' are ignored; surrounding whitespace is trimmed; a relative path is
// relative to the manifest's own folder, so a manifest travels with its dataset. Each sequence's
// outputs go to OUT/<the folder's name>, so two lines may not name folders of the same name.
#pragma once

#include <string>
#include <vector>

namespace mbtrack {

struct ManifestEntry {
  int line = 0;      // 1-based line of the manifest
  std::string path;  // the folder, resolved against the manifest's folder
  std::string name;  // its last path component: the name of its output folder
};

/// Reads a manifest. Throws std::runtime_error naming the file (and line) for a missing or
/// unreadable file, a manifest without entries, a line whose folder has no name ("/", ".."), or
/// two lines with the same folder name. Folders are not checked here: a missing one fails only
/// its own sequence when the manifest is run.
std::vector<ManifestEntry> ReadManifest(const std::string& path);

/// Shard I of N (1-based): entry k (0-based, in manifest order) belongs to shard k mod N + 1,
/// so the shards of one manifest are disjoint, together hold every entry, and stay balanced
/// when the lines are sorted by size.
struct Shard {
  int index = 1;
  int count = 1;
  bool Contains(int entry) const { return entry % count == index - 1; }
};

/// Parses "I/N" with 1 <= I <= N; throws std::invalid_argument naming the option otherwise.
Shard ParseShard(const std::string& text);

}  // namespace mbtrack
