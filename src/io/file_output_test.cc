#include "mbtrack/io/file_output.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace mbtrack {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mbtrack_file_output_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string Contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Only the final file remains: no temporary names left in the folder.
int FilesIn(const fs::path& d) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++n;
  return n;
}

TEST(FileOutput, WritesAndReplacesWholeFiles) {
  const fs::path d = TempDir("replace");
  const std::string path = (d / "out.json").string();
  WriteTextFile(path, "first\n");
  WriteTextFile(path, "second\n");
  EXPECT_EQ(Contents(path), "second\n");
  EXPECT_EQ(FilesIn(d), 1);
}

TEST(FileOutput, TemporaryNameIsHiddenAndKeepsTheExtension) {
  const std::string t = TemporaryPathFor("/some/folder/000012.png");
  EXPECT_EQ(fs::path(t).parent_path(), "/some/folder");
  EXPECT_EQ(fs::path(t).filename().string().front(), '.');
  EXPECT_EQ(fs::path(t).extension(), ".png");
  EXPECT_NE(t, TemporaryPathFor("/some/folder/000012.png"));
}

TEST(FileOutput, FailuresNameTheFileAndLeaveNothing) {
  const fs::path d = TempDir("fail");
  WriteTextFile((d / "a_file").string(), "x");
  for (const std::string& path : {(d / "a_file" / "out.json").string(),  // parent is a file
                                  (d / "missing" / "out.json").string(), d.string()}) {
    try {
      WriteTextFile(path, "text");
      ADD_FAILURE() << "wrote " << path;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(FilesIn(d), 1);
}

TEST(FileOutput, DiskFullIsAnErrorNamingTheFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  try {
    WriteTextFile("/dev/full", std::string(1 << 16, 'x'));
    ADD_FAILURE() << "wrote to /dev/full";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/dev/full"), std::string::npos) << what;
    EXPECT_NE(what.find("No space left"), std::string::npos) << what;
  }
  EXPECT_TRUE(fs::is_character_file("/dev/full"));  // written in place, never renamed over
}

TEST(FileOutput, AnUncommittedWriterLeavesNoFileAndKeepsTheOldOne) {
  const fs::path d = TempDir("uncommitted");
  const std::string path = (d / "poses.jsonl").string();
  WriteTextFile(path, "old\n");
  {
    AtomicFileWriter w(path);
    w.Append("new line 1\n");
    EXPECT_EQ(Contents(w.temporary_path()), "new line 1\n");  // flushed
  }
  EXPECT_EQ(Contents(path), "old\n");
  EXPECT_EQ(FilesIn(d), 1);
  AtomicFileWriter w(path);
  w.Append("new\n");
  w.Commit();
  EXPECT_EQ(Contents(path), "new\n");
  EXPECT_EQ(FilesIn(d), 1);
}

}  // namespace
}  // namespace mbtrack
