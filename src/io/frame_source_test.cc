#include "mbtrack/io/frame_source.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>

#include "mbtrack/io/openni_source.h"
#include "mbtrack_testing/errors.h"
#include "mbtrack_testing/temp_dir.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::MessageOf;

// A 4x3 sequence of `frames` depth + colour frames numbered from `first`.
std::string WriteSmallSequence(const std::string& name, int first, int frames) {
  const std::string dir = FreshDir(name);
  WriteSequenceCamera(dir, {4, 3, 300.0, 300.0, 1.5, 1.0});
  for (int i = first; i < first + frames; ++i) {
    SequenceFrame f;
    f.index = i;
    f.depth_mm = Image<float>(4, 3, 700.0f + i);
    f.rgb = Image<Rgb8>(4, 3, Rgb8{10, 20, static_cast<std::uint8_t>(i)});
    WriteSequenceFrame(dir, f);
  }
  return dir;
}

TEST(ClassifyFrameInput, CamerasRecordingsFoldersAndUnknownSchemes) {
  EXPECT_EQ(ClassifyFrameInput("openni:"), FrameInputKind::kOpenNiDevice);
  EXPECT_EQ(ClassifyFrameInput("openni:Dummy"), FrameInputKind::kOpenNiDevice);
  EXPECT_EQ(ClassifyFrameInput("rec.oni"), FrameInputKind::kOpenNiFile);
  EXPECT_EQ(ClassifyFrameInput("dir/rec.oni"), FrameInputKind::kOpenNiFile);
  EXPECT_EQ(ClassifyFrameInput("seq"), FrameInputKind::kFolder);
  EXPECT_EQ(ClassifyFrameInput("./a:b"), FrameInputKind::kFolder);  // a path, not a scheme
  EXPECT_EQ(MessageOf([] { ClassifyFrameInput("foo:bar"); }),
            "foo:bar: unknown input scheme \"foo:\" (inputs are a sequence folder, FILE.oni, openni: or "
            "openni:URI)");
  EXPECT_THROW(ClassifyFrameInput(""), std::invalid_argument);
  // A folder that happens to look like a scheme is still a folder.
  const std::string dir = FreshDir("x") + "/foo:bar";
  fs::create_directories(dir);
  EXPECT_EQ(ClassifyFrameInput(dir), FrameInputKind::kFolder);
}

TEST(OpenFrameSource, FolderReadsEveryFrameThenEnds) {
  const std::string dir = WriteSmallSequence("folder", 5, 3);
  const std::unique_ptr<FrameSource> s = OpenFrameSource(dir, SequenceFormat::kMbtrack);
  EXPECT_EQ(s->num_frames(), 3);
  EXPECT_EQ(s->camera().intrinsics.width, 4);
  EXPECT_EQ(s->groundtruth_path(), "");
  SequenceFrame f;
  for (int i = 5; i < 8; ++i) {
    ASSERT_TRUE(s->Next(&f));
    EXPECT_EQ(f.index, i);
    EXPECT_EQ(f.depth_mm(0, 0), 700.0f + i);
    EXPECT_EQ(f.rgb(3, 2)[2], i);
  }
  EXPECT_FALSE(s->Next(&f));
}

TEST(OpenFrameSource, FolderRunsThePrepareStepOnEveryFrame) {
  const std::string dir = WriteSmallSequence("prepare", 0, 4);
  FrameSourceOptions o;
  std::atomic<int> calls = 0;
  o.prepare = [&calls](SequenceFrame& f) {
    ++calls;
    f.skin = Image<std::uint8_t>(4, 3, static_cast<std::uint8_t>(f.rgb(0, 0)[2] + 1));
    f.skin_ms = f.index;
  };
  const std::unique_ptr<FrameSource> s = OpenFrameSource(dir, SequenceFormat::kMbtrack, o);
  SequenceFrame f;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(s->Next(&f));
    EXPECT_EQ(f.index, i);
    EXPECT_EQ(f.skin(3, 2), i + 1);  // prepared from this frame's own colour
    EXPECT_EQ(f.skin_ms, i);
  }
  EXPECT_FALSE(s->Next(&f));
  EXPECT_EQ(calls, 4);
}

TEST(OpenFrameSource, UnreadableFrameIsSkippableAndNamed) {
  const std::string dir = WriteSmallSequence("unreadable", 0, 3);
  const std::string bad = SequenceFramePath(dir, "depth", 1);
  std::ofstream(bad, std::ios::trunc) << "truncated";
  const std::unique_ptr<FrameSource> s = OpenFrameSource(dir, SequenceFormat::kMbtrack);
  SequenceFrame f;
  ASSERT_TRUE(s->Next(&f));
  try {
    s->Next(&f);
    ADD_FAILURE() << "read a truncated frame";
  } catch (const UnreadableFrameError& e) {
    EXPECT_EQ(e.index(), 1);
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  ASSERT_TRUE(s->Next(&f));  // and goes on
  EXPECT_EQ(f.index, 2);
  EXPECT_FALSE(s->Next(&f));
}

TEST(OpenFrameSource, ErrorsNameTheInput) {
  EXPECT_NE(MessageOf([] {
              OpenFrameSource("/no/such/folder", SequenceFormat::kMbtrack);
            }).find("/no/such/folder: no such sequence folder"),
            std::string::npos);
  EXPECT_THROW(OpenFrameSource("foo:bar", SequenceFormat::kMbtrack), std::invalid_argument);
  EXPECT_EQ(MessageOf([] { OpenFrameSource("openni:", SequenceFormat::kNyu); }),
            "openni: --format applies to sequence folders, not to cameras or .oni recordings");
  const std::string missing = MessageOf([] { OpenFrameSource("missing.oni", SequenceFormat::kMbtrack); });
  EXPECT_EQ(missing, OpenNiAvailable() ? "missing.oni: no such file"
                                       : "missing.oni: mbtrack was built without OpenNI2 (install libopenni2-dev "
                                         "and rebuild)");
}

TEST(OpenFrameSource, OpenNiInputsGoToOpenNi) {
  if (!OpenNiAvailable()) {
    EXPECT_EQ(MessageOf([] { OpenFrameSource("openni:", SequenceFormat::kMbtrack); }),
              "openni: mbtrack was built without OpenNI2 (install libopenni2-dev and rebuild)");
    return;
  }
  const std::unique_ptr<FrameSource> s = OpenFrameSource("openni:Dummy", SequenceFormat::kMbtrack);
  EXPECT_EQ(s->num_frames(), -1);
  EXPECT_EQ(s->camera().intrinsics.width, 320);
  SequenceFrame f;
  EXPECT_TRUE(s->Next(&f));
}

}  // namespace
}  // namespace mbtrack
