#include "mbtrack/apps/record_command.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "mbtrack/apps/cli.h"
#include "mbtrack/io/file_output.h"
#include "mbtrack/io/frame_source.h"
#include "mbtrack/io/json_io.h"
#include "mbtrack/io/openni_source.h"
#include "mbtrack/io/sequence.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;

// Where the frames came from, for whoever tracks the folder later: a nominal field of view or
// colour that is not registered explains a worse fit than the camera could give.
void WriteRecordingJson(const RecordOptions& o, const RecordSummary& s) {
  const nlohmann::json j = {{"input", o.input},
                            {"device", s.device},
                            {"frames", s.frames},
                            {"dropped_frames", s.dropped_frames},
                            {"intrinsics", s.intrinsics_origin},
                            {"color", s.color},
                            {"notes", s.notes}};
  WriteTextFile((fs::path(o.out_dir) / "recording.json").string(), j.dump(2) + "\n");
}

}  // namespace

std::string RecordOptions::Validate() const {
  if (input.empty()) return "--input is required (openni:, openni:URI or FILE.oni)";
  if (out_dir.empty()) return "--out is required";
  if (frames < 0) return "--frames must be >= 0 (0: until the stream ends), got " + std::to_string(frames);
  return {};
}

std::string RecordSummary::Report() const {
  char camera[160];
  std::snprintf(camera, sizeof camera, "%dx%d fx=%.2f fy=%.2f cx=%.2f cy=%.2f", intrinsics.width, intrinsics.height,
                intrinsics.fx, intrinsics.fy, intrinsics.cx, intrinsics.cy);
  std::string r = "frames: " + std::to_string(frames) + "\n";
  r += "dropped_frames: " + std::to_string(dropped_frames) + "\n";
  r += "device: " + device + "\n";
  r += "camera: " + std::string(camera) + "\n";
  r += "intrinsics: " + intrinsics_origin + "\n";
  r += "color: " + color + "\n";
  r += "sequence: " + sequence_dir + "\n";
  return r;
}

RecordSummary RunRecord(const RecordOptions& o, const std::function<void(int)>& progress) {
  if (auto msg = o.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  if (ClassifyFrameInput(o.input) == FrameInputKind::kFolder) {
    throw std::invalid_argument(o.input +
                                ": record reads a camera (openni:, openni:URI) or an OpenNI recording "
                                "(FILE.oni), not a sequence folder");
  }
  std::error_code ec;
  if (fs::exists(o.out_dir, ec) && !(fs::is_directory(o.out_dir, ec) && fs::is_empty(o.out_dir, ec))) {
    throw std::runtime_error(o.out_dir + ": exists and is not an empty folder (record writes a new sequence folder)");
  }
  OpenNiOptions oo;
  oo.end_on_interrupt = true;  // Ctrl-C ends a live recording with every frame so far written
  const std::unique_ptr<OpenNiSource> source = OpenNiSource::Open(o.input, oo);

  RecordSummary s;
  s.device = source->device_name();
  s.intrinsics = source->camera().intrinsics;
  s.intrinsics_origin = source->intrinsics_origin();
  s.color = !source->has_color() ? "none" : source->registered() ? "registered" : "unregistered";
  s.sequence_dir = o.out_dir;
  WriteSequenceCamera(o.out_dir, s.intrinsics);
  SequenceFrame frame;
  while (o.frames == 0 || s.frames < o.frames) {
    if (!source->Next(&frame)) break;
    WriteSequenceFrame(o.out_dir, frame);
    ++s.frames;
    if (progress) progress(s.frames);
  }
  if (s.frames == 0) {
    throw std::runtime_error(o.input + ": the stream ended before its first frame (" + o.out_dir + " has no frames)");
  }
  s.dropped_frames = source->dropped_frames();
  // Colour given up before the first frame (none came with the first depth frames) shows only now.
  if (s.color != "none" && !source->has_color()) s.color = "none";
  s.notes = source->notes();
  WriteRecordingJson(o, s);
  return s;
}

void RegisterRecordCommand(CLI::App* app) {
  auto o = std::make_shared<RecordOptions>();
  CLI::App* record = app->add_subcommand(
      "record", "Record a depth camera (OpenNI2) or an .oni recording as a sequence folder, to track later");
  record->add_option("--input", o->input, "openni: (first camera), openni:URI or FILE.oni")->required();
  record->add_option("--out", o->out_dir, "New sequence folder")->required();
  record->add_option("--frames", o->frames, "Stop after N frames (0: until the stream ends; Ctrl-C ends a camera's)");
  record->callback([o] {
    const bool tty = isatty(fileno(stderr));
    const RecordSummary s = RunRecord(*o, [tty](int frames) {
      if (tty) std::fprintf(stderr, "\rrecording: %d frames (Ctrl-C stops)", frames);
    });
    if (tty) std::fprintf(stderr, "\n");
    for (const std::string& note : s.notes) std::fprintf(stderr, "mbtrack: warning: %s\n", note.c_str());
    std::printf("%s", s.Report().c_str());
  });
}

}  // namespace mbtrack
