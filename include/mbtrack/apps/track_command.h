// `mbtrack track`: tracking of one hand (attachment B) or two interacting hands (attachment C,
// --hands 2) through a depth (+ colour) sequence, poses out as JSON lines, an optional overlay
// video.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mbtrack/io/frame_source.h"  // RunTrack reads any frame source
#include "mbtrack/observe/skin_detector.h"
#include "mbtrack/track/hand_mode.h"
#include "mbtrack/track/two_hand_mode.h"

namespace mbtrack {

enum class TrackInit { kAuto, kGroundTruth };

struct TrackOptions {
  std::string input_dir;           // a folder, FILE.oni, openni: or openni:URI (io/frame_source.h)
  std::string format = "mbtrack";  // or "nyu"
  std::string poses_path;          // output JSON lines
  std::string overlay_path;        // optional: OUT.mp4 | OUT.avi | OUTDIR
  std::string hand_spec_path;      // optional hand dimensions
  std::string side = "right";      // one hand: right, left, or auto (the start decides)
  std::string view = "facing";     // two hands: facing or egocentric (the sides' convention)
  int hands = 1;                   // 1 or 2 (left and right, tracked jointly)
  double collision_weight = TwoHandTrackerOptions{}.collision_weight;  // two hands: interpenetration weight
  std::string skin_model_path;  // optional skin colour model (default: the built-in prior)
  bool depth_only = false;      // ignore colour even when the sequence has it
  SkinDetectorOptions skin;
  TrackInit init = TrackInit::kAuto;
  int threads = 0;
  int max_frames = 0;  // 0 = all
  /// The search settings; for two hands the command line's default generations are 45
  /// (attachment C) instead of 25.
  HandTrackerOptions tracker;
};

struct TrackSummary {
  int frames = 0;
  int with_pose = 0;
  int lost = 0;             // frames where a hand was lost
  int initializations = 0;  // frames where a hand was (re-)initialized
  /// Frames whose files could not be read (corrupt, truncated, wrong size): each is written as
  /// a record with status "unreadable" and skipped; one message per frame, naming the file.
  std::vector<std::string> unreadable_frames;
  double estimation_seconds = 0;      // inside the tracker only
  double total_seconds = 0;           // reading, tracking, writing
  double skin_seconds = 0;            // skin detection (part of estimation)
  double segmentation_seconds = 0;    // hand segmentation (part of estimation)
  double search_seconds = 0;          // PSO searches (part of estimation)
  std::optional<HandSize> hand_size;  // estimated by --calibrate-size (one hand)
  std::string overlay_codec;          // with an overlay: OverlayWriter::codec()
  /// Frames tracked (unreadable ones excluded) per second inside the tracker; 0 when none was.
  double frames_per_second() const {
    const int tracked = frames - static_cast<int>(unreadable_frames.size());
    return tracked > 0 && estimation_seconds > 0 ? tracked / estimation_seconds : 0.0;
  }
  double end_to_end_frames_per_second() const { return frames / std::max(total_seconds, 1e-9); }
};

/// Tracks the sequence and writes one record per frame (frames without a pose carry a status).
/// The poses file (and a video overlay) appear complete when the run ends, or not at all when
/// it stops with an error (io/file_output.h). A live camera runs until max_frames, the end of
/// its stream or Ctrl-C, which ends the run like the end of a sequence (poses committed).
/// `progress(done, total)` is called after every frame when set and the total is known (not
/// for a live camera without max_frames).
TrackSummary RunTrack(const TrackOptions& options, const std::function<void(int, int)>& progress = nullptr);

}  // namespace mbtrack
