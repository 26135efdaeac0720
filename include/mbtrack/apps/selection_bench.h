// `mbtrack bench selection`: how often hand selection (observe/hand_selection.h) picks the hand
// in random synthetic person scenes (`synth --scene person`: face, neck, torso, forearm in view)
// and whether real hand-only frames are still accepted. docs/hand_selection.md has the numbers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mbtrack/observe/hand_selection.h"

namespace CLI {
class App;
}

namespace mbtrack {

struct SelectionBenchOptions {
  int scenes = 100;
  std::uint64_t seed = 1;          // scenes use seeds seed .. seed + scenes - 1
  int hands = 1;                   // 2: both hands must be among the two best candidates
  std::string sensor = "kinect1";  // SensorPreset name
  bool depth_only = false;         // no skin mask: regions from depth alone
  /// Scenes without a hand (`synth --no-hands`): counts the scenes where anything is accepted;
  /// the report ends with `no_hand_false_accept_pct: X`.
  bool no_hands = false;
  /// Sequence folders (mbtrack layout with groundtruth.jsonl): their first frame is scored too.
  std::vector<std::string> real_dirs;
  bool verbose = false;  // a line per scene, not only per failure
  /// When set: writes DIR/scene_SEED.png per missed scene (colour, the best candidate's mask
  /// tinted green, the others blue, the true hand's outline red).
  std::string dump_dir;
  HandSelectionOptions selection;
  /// A candidate is correct when its palm estimate lies within this of the true palm centre and
  /// at least min_precision of its pixels are the hand's.
  double max_error_mm = 40.0;
  double min_precision = 0.7;

  std::string Validate() const;
};

/// Runs the experiment; the report ends with `selection_correct_pct: X` (synthetic scenes) or,
/// with scenes = 0, `real_accepted_pct: X`.
std::string RunSelectionBench(const SelectionBenchOptions& options);

void RegisterSelectionBenchCommand(CLI::App* bench);

}  // namespace mbtrack
