// Where RGB-D frames come from: a sequence folder (io/sequence.h), a live depth camera or an
// OpenNI recording (io/openni_source.h), behind one interface, so that `mbtrack track` and
// `mbtrack record` read any of them the same way.
//
// Inputs: "openni:" (the first camera OpenNI2 finds), "openni:URI" (a given device URI), a file
// ending in ".oni" (an OpenNI recording), anything else a sequence folder. A name that looks
// like another scheme ("foo:bar") and is no existing path is an error, not a folder.
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/parallel.h"
#include "mbtrack/io/sequence.h"

namespace mbtrack {

enum class FrameInputKind { kFolder, kOpenNiDevice, kOpenNiFile };

/// What `input` names, without opening it. Throws std::invalid_argument for an unknown scheme
/// ("foo:bar" that is no existing path) or an empty input.
FrameInputKind ClassifyFrameInput(const std::string& input);

/// A frame that could not be read but can be skipped (a corrupt or truncated file of a
/// folder): the source has moved past it. what() names the file.
class UnreadableFrameError : public std::runtime_error {
 public:
  UnreadableFrameError(int index, const std::string& what) : std::runtime_error(what), index_(index) {}
  /// The index the frame would have had (SequenceFrame::index).
  int index() const { return index_; }

 private:
  int index_;
};

/// Frames one after another, in the depth camera's frame (colour registered to depth, same
/// size). Not thread-safe.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The camera of every frame's depth (and colour) image.
  virtual const Camera& camera() const = 0;
  /// Number of frames, or -1 for a live stream (it ends when the camera stops or, with
  /// FrameSourceOptions::end_live_on_interrupt, at Ctrl-C).
  virtual int num_frames() const = 0;
  /// The input's ground truth (groundtruth.jsonl), or empty when it has none.
  virtual std::string groundtruth_path() const { return {}; }
  /// Reads the next frame into *frame; false at the end. Throws UnreadableFrameError for a
  /// frame that can be skipped, std::runtime_error naming the input for an error that ends the
  /// stream (a camera unplugged).
  virtual bool Next(SequenceFrame* frame) = 0;
};

struct FrameSourceOptions {
  /// Live streams: Ctrl-C (SIGINT) ends the stream (Next() returns false) instead of the
  /// process, so that the caller can keep what it has; a second Ctrl-C kills as usual.
  bool end_live_on_interrupt = false;
  /// Run on every frame as it is read, before Next() returns it: a folder runs it on the
  /// thread that decodes the next frame while the caller works on the current one, so work
  /// that depends on the frame alone (the skin map, io/frame_tracker.h) leaves the caller's
  /// path; a camera or recording runs it in Next(). Must be thread-safe. Empty = none.
  std::function<void(SequenceFrame&)> prepare;
  /// A folder reads ahead as tasks of this team (io/read_ahead.h): give the tracker's, so that
  /// its workers share the cores between reading and search. Null = a thread of its own.
  std::shared_ptr<ThreadTeam> team;
};

/// Opens `input` (see above); `format` applies to folders (kNyu with a camera is an error).
/// Throws std::invalid_argument for an unknown scheme, std::runtime_error naming the input when
/// it cannot be opened (a folder's errors are SequenceReader::Open's).
std::unique_ptr<FrameSource> OpenFrameSource(const std::string& input, SequenceFormat format,
                                             const FrameSourceOptions& options = {});

}  // namespace mbtrack
