#include "mbtrack/io/manifest.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace mbtrack {
namespace {

namespace fs = std::filesystem;

std::string WriteManifest(const std::string& name, const std::string& text) {
  const fs::path d = fs::temp_directory_path() / ("mbtrack_manifest_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  const fs::path p = d / "list.txt";
  std::ofstream(p) << text;
  return p.string();
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadManifest(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Manifest, ResolvesRelativeFoldersAgainstTheManifestAndSkipsComments) {
  const std::string path = WriteManifest("resolve", "# a dataset\n\n  seqs/a  \n/data/b/\n../c\r\n");
  const fs::path base = fs::path(path).parent_path();
  const std::vector<ManifestEntry> e = ReadManifest(path);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].line, 3);
  EXPECT_EQ(e[0].path, (base / "seqs/a").string());
  EXPECT_EQ(e[0].name, "a");
  EXPECT_EQ(e[1].path, "/data/b/");
  EXPECT_EQ(e[1].name, "b");  // the trailing separator names nothing
  EXPECT_EQ(e[2].line, 5);
  EXPECT_EQ(e[2].name, "c");
}

TEST(Manifest, RejectsCollidingNamesEmptyManifestsAndMissingFiles) {
  const std::string collide = WriteManifest("collide", "x/seq\ny/other\nz/seq\n");
  const std::string msg = ErrorOf(collide);
  EXPECT_NE(msg.find(collide + ":3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 1"), std::string::npos) << msg;
  EXPECT_NE(ErrorOf(WriteManifest("empty", "# nothing\n\n")).find("no sequence folders"), std::string::npos);
  EXPECT_NE(ErrorOf("/nonexistent/list.txt").find("/nonexistent/list.txt: cannot open"), std::string::npos);
  EXPECT_NE(ErrorOf(WriteManifest("noname", "/\n")).find("no folder name"), std::string::npos);
}

TEST(Manifest, ShardsAreDisjointAndCoverEveryEntry) {
  for (int count = 1; count <= 5; ++count) {
    std::vector<int> owners(17, 0);
    for (int index = 1; index <= count; ++index) {
      const Shard s = ParseShard(std::to_string(index) + "/" + std::to_string(count));
      for (int k = 0; k < 17; ++k) owners[k] += s.Contains(k);
    }
    for (int k = 0; k < 17; ++k) EXPECT_EQ(owners[k], 1) << "entry " << k << " of " << count << " shards";
  }
}

TEST(Manifest, ParseShardRejectsMalformedText) {
  for (const char* bad : {"", "1", "0/2", "3/2", "1/0", "a/b", "1/2x", "-1/2", "1//2"}) {
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
  }
  const Shard s = ParseShard("2/8");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 8);
}

}  // namespace
}  // namespace mbtrack
