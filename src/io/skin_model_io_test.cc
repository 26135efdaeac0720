#include "mbtrack/io/skin_model_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace mbtrack {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("mbtrack_skin_" + name)).string();
}

void ExpectSameTable(const SkinModel& a, const SkinModel& b, double tol) {
  ASSERT_EQ(a.bins(), b.bins());
  EXPECT_EQ(a.skin_prior(), b.skin_prior());
  for (int i = 0; i < a.bins(); ++i)
    for (int j = 0; j < a.bins(); ++j) ASSERT_NEAR(a.ProbabilityOfBin(i, j), b.ProbabilityOfBin(i, j), tol);
}

TEST(SkinModelIo, RoundTripKeepsTheClassifier) {
  const SkinModel m = DefaultSkinModel();
  const std::string path = TempPath("model.json");
  WriteSkinModel(path, m);
  ExpectSameTable(m, ReadSkinModel(path), 1e-5);
}

TEST(SkinModelIo, ShippedDefaultFileIsTheDefaultModel) {
  ExpectSameTable(DefaultSkinModel(), ReadSkinModel(std::string(MBTRACK_SOURCE_DIR) + "/" + kDefaultSkinModelFile),
                  1e-5);
}

TEST(SkinModelIo, BadFilesGiveClearErrors) {
  const std::string path = TempPath("bad.json");
  const std::pair<std::string, std::string> cases[] = {
      {"{", "invalid JSON"},
      {R"({"format": "other"})", "not a skin model"},
      {R"({"format": "mbtrack_skin_model", "chrominance": "rgb"})", "chrominance"},
      {R"({"format": "mbtrack_skin_model", "chrominance": "bt601_cbcr_intensity_normalised", "bins": 2, "skin_prior": 0.5, "skin": [1, 0, 0, 0], "nonskin": [1, 0, 0]})",
       "bins^2"},
      {R"({"format": "mbtrack_skin_model", "chrominance": "bt601_cbcr_intensity_normalised", "bins": 2, "skin_prior": 1.5, "skin": [1, 0, 0, 0], "nonskin": [1, 0, 0, 0]})",
       "prior"},
      {R"({"format": "mbtrack_skin_model", "chrominance": "bt601_cbcr_intensity_normalised", "bins": 2, "skin_prior": 0.5, "skin": [1, 0, 0, "x"], "nonskin": [1, 0, 0, 0]})",
       "numbers only"},
      {R"({"format": "mbtrack_skin_model", "chrominance": "bt601_cbcr_intensity_normalised", "bins": 2.5})", "bins"},
      // Fuzzing findings (docs/reliability.md): fields of the wrong type.
      {R"({"format": 1})", "not a skin model"},
      {R"({"format": "mbtrack_skin_model", "chrominance": []})", "chrominance"},
      {R"([1, 2])", "not a skin model"},
  };
  for (const auto& [text, message] : cases) {
    std::ofstream(path) << text;
    try {
      ReadSkinModel(path);
      ADD_FAILURE() << "accepted " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ReadSkinModel(TempPath("missing.json")), std::runtime_error);
  EXPECT_THROW(WriteSkinModel("/nonexistent/dir/m.json", DefaultSkinModel()), std::runtime_error);
}

}  // namespace
}  // namespace mbtrack
