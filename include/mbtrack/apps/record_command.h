// `mbtrack record`: a depth camera's stream (or an OpenNI recording) written as a sequence folder
// in mbtrack's layout (io/sequence.h), so that it can be tracked later (`mbtrack track --input
// DIR`) and shared. The folder also gets recording.json: where the frames came from and how its
// camera.json was found (docs/cameras.md).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "mbtrack/core/camera.h"

namespace mbtrack {

struct RecordOptions {
  std::string input;    // openni:, openni:URI or FILE.oni
  std::string out_dir;  // a new sequence folder (absent or empty)
  int frames = 0;       // 0 = until the stream ends (a recording's end, Ctrl-C for a camera)

  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

struct RecordSummary {
  int frames = 0;
  int dropped_frames = 0;  // a live camera's frames lost while a frame was being written
  std::string device;
  Intrinsics intrinsics;
  std::string intrinsics_origin;   // "device" or "nominal" (io/openni_source.h)
  std::string color;               // "registered", "unregistered" or "none"
  std::vector<std::string> notes;  // what the source could not do (OpenNiSource::notes())
  std::string sequence_dir;

  /// "key: value" lines, `frames:` first and `sequence:` last.
  std::string Report() const;
};

/// Records `options.input` into `options.out_dir`. Throws std::invalid_argument for bad options
/// or a sequence folder as input, std::runtime_error naming the input or folder when the camera
/// cannot be opened, the folder exists and is not empty, no frame arrives or a file cannot be
/// written. `progress(frames)` is called after every frame when set.
RecordSummary RunRecord(const RecordOptions& options, const std::function<void(int)>& progress = nullptr);

}  // namespace mbtrack
