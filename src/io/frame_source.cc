#include "mbtrack/io/frame_source.h"

#include <cctype>
#include <filesystem>

#include "mbtrack/io/openni_source.h"
#include "mbtrack/io/read_ahead.h"

namespace mbtrack {
namespace {

// A sequence folder read frame after frame; a frame whose files cannot be read is reported as
// UnreadableFrameError with SequenceReader::Read's message, and the next call goes on. The next
// frame is decoded (and prepared) on another thread while the caller works on this one
// (io/read_ahead.h): SequenceReader::Read is const and thread-safe, and the frames come out in
// order, the same as without it.
class FolderSource : public FrameSource {
 public:
  FolderSource(SequenceReader reader, std::function<void(SequenceFrame&)> prepare, std::shared_ptr<ThreadTeam> team)
      : reader_(std::move(reader)),
        prepare_(std::move(prepare)),
        frames_(
            reader_.num_frames(),
            [this](int i) {
              SequenceFrame frame = reader_.Read(i);
              if (prepare_) prepare_(frame);
              return frame;
            },
            std::move(team)) {}
  const Camera& camera() const override { return reader_.camera(); }
  int num_frames() const override { return reader_.num_frames(); }
  std::string groundtruth_path() const override { return reader_.groundtruth_path(); }
  bool Next(SequenceFrame* frame) override {
    if (frames_.done()) return false;
    const int i = frames_.next_index();
    try {
      *frame = frames_.Next();
    } catch (const std::runtime_error& e) {
      throw UnreadableFrameError(reader_.first_index() + i, e.what());
    }
    return true;
  }

 private:
  SequenceReader reader_;
  std::function<void(SequenceFrame&)> prepare_;
  ReadAhead<SequenceFrame> frames_;  // last: destroyed (its read waited for) before the reader
};

// "name:" at the start, as in a URI (RFC 3986: a letter, then letters, digits, + - .); the
// scheme of two letters or more, so that "C:" stays a path.
std::string SchemeOf(const std::string& input) {
  const size_t colon = input.find(':');
  if (colon == std::string::npos || colon < 2 || !std::isalpha(static_cast<unsigned char>(input[0]))) return {};
  for (size_t i = 1; i < colon; ++i) {
    const unsigned char c = static_cast<unsigned char>(input[i]);
    if (!std::isalnum(c) && c != '+' && c != '-' && c != '.') return {};
  }
  return input.substr(0, colon);
}

// A camera or recording with the prepare step run in Next().
class PreparingSource : public FrameSource {
 public:
  PreparingSource(std::unique_ptr<FrameSource> source, std::function<void(SequenceFrame&)> prepare)
      : source_(std::move(source)), prepare_(std::move(prepare)) {}
  const Camera& camera() const override { return source_->camera(); }
  int num_frames() const override { return source_->num_frames(); }
  std::string groundtruth_path() const override { return source_->groundtruth_path(); }
  bool Next(SequenceFrame* frame) override {
    if (!source_->Next(frame)) return false;
    prepare_(*frame);
    return true;
  }

 private:
  std::unique_ptr<FrameSource> source_;
  std::function<void(SequenceFrame&)> prepare_;
};

}  // namespace

FrameInputKind ClassifyFrameInput(const std::string& input) {
  if (input.empty())
    throw std::invalid_argument("--input is empty (a sequence folder, FILE.oni, openni: or openni:URI)");
  const std::string scheme = SchemeOf(input);
  if (scheme == "openni") return FrameInputKind::kOpenNiDevice;
  if (input.size() > 4 && input.ends_with(".oni")) return FrameInputKind::kOpenNiFile;
  std::error_code ec;
  if (!scheme.empty() && !std::filesystem::exists(input, ec)) {
    throw std::invalid_argument(input + ": unknown input scheme \"" + scheme +
                                ":\" (inputs are a sequence folder, FILE.oni, openni: or openni:URI)");
  }
  return FrameInputKind::kFolder;
}

std::unique_ptr<FrameSource> OpenFrameSource(const std::string& input, SequenceFormat format,
                                             const FrameSourceOptions& options) {
  const FrameInputKind kind = ClassifyFrameInput(input);
  if (kind == FrameInputKind::kFolder) {
    return std::make_unique<FolderSource>(SequenceReader::Open(input, format), options.prepare, options.team);
  }
  if (format != SequenceFormat::kMbtrack) {
    // Named as io/openni_source.h names it.
    const std::string name = input == "openni:" ? "openni" : input;
    throw std::invalid_argument(name + ": --format applies to sequence folders, not to cameras or .oni recordings");
  }
  OpenNiOptions o;
  o.end_on_interrupt = options.end_live_on_interrupt;
  std::unique_ptr<FrameSource> source = OpenNiSource::Open(input, o);
  if (!options.prepare) return source;
  return std::make_unique<PreparingSource>(std::move(source), options.prepare);
}

}  // namespace mbtrack
