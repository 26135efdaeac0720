#include "mbtrack/optimize/population.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "mbtrack/optimize/test_functions.h"

namespace mbtrack {
namespace {

TEST(PopulationTest, UniformPopulationFillsTheBox) {
  const Bounds bounds{{-1.0, 10.0}, {1.0, 10.5}};
  Rng rng(1);
  const std::vector<double> population = UniformPopulation(bounds, 50, &rng);
  ASSERT_EQ(population.size(), 100u);
  EXPECT_EQ(ValidatePopulation(population, 50, bounds), "");
  Rng same(1);
  EXPECT_EQ(population, UniformPopulation(bounds, 50, &same));
}

TEST(PopulationTest, PerturbedPopulationKeepsCandidateZeroExactly) {
  const Bounds bounds = Bounds::Uniform(3, -1.0, 1.0);
  const std::vector<double> center = {0.1, -0.95, 0.3};
  const std::vector<double> spread = {0.05, 0.2, 0.0};
  Rng rng(2);
  const std::vector<double> population = PerturbedPopulation(center, spread, 40, bounds, &rng);
  ASSERT_EQ(population.size(), 120u);
  EXPECT_EQ(std::vector<double>(population.begin(), population.begin() + 3), center);
  EXPECT_EQ(ValidatePopulation(population, 40, bounds), "");  // clamped into the box
  bool moved = false, clamped = false;
  for (int i = 1; i < 40; ++i) {
    const auto candidate = Candidate(population, i, 3);
    moved = moved || candidate[0] != center[0];
    clamped = clamped || candidate[1] == -1.0;
    EXPECT_EQ(candidate[2], center[2]);  // zero spread: untouched
    EXPECT_LT(std::abs(candidate[0] - center[0]), 0.05 * 6);
  }
  EXPECT_TRUE(moved);
  EXPECT_TRUE(clamped);
}

TEST(PopulationTest, PerturbedPopulationRejectsBadInput) {
  const Bounds bounds = Bounds::Uniform(2, -1.0, 1.0);
  Rng rng(3);
  const std::vector<double> center = {0.0, 0.0}, spread = {0.1, 0.1};
  EXPECT_THROW(PerturbedPopulation(center, spread, 0, bounds, &rng), std::invalid_argument);
  EXPECT_THROW(PerturbedPopulation(std::vector<double>{0.0}, spread, 4, bounds, &rng), std::invalid_argument);
  EXPECT_THROW(PerturbedPopulation(center, std::vector<double>{0.1, -0.1}, 4, bounds, &rng), std::invalid_argument);
  EXPECT_THROW(PerturbedPopulation(std::vector<double>{0.0, 2.0}, spread, 4, bounds, &rng), std::invalid_argument);
}

TEST(PopulationTest, ValidatePopulationNamesTheOffender) {
  const Bounds bounds = Bounds::Uniform(2, 0.0, 1.0);
  EXPECT_EQ(ValidatePopulation(std::vector<double>{0.5, 0.5, 0.5}, 2, bounds),
            "population has 3 values, expected 2 x 2");
  EXPECT_EQ(ValidatePopulation(std::vector<double>{0.5, 0.5, std::nan(""), 0.5}, 2, bounds),
            "population: candidate 1, dimension 0: value nan is outside [0.000000, 1.000000]");
}

TEST(PopulationTest, CheckProblemAndSanitizeScores) {
  TestFunctionObjective sphere(TestFunction::kSphere, 2);
  EXPECT_NO_THROW(CheckProblem(sphere, Bounds::Uniform(2, -1.0, 1.0)));
  EXPECT_THROW(CheckProblem(sphere, Bounds::Uniform(3, -1.0, 1.0)), std::invalid_argument);
  EXPECT_THROW(CheckProblem(sphere, Bounds{}), std::invalid_argument);
  std::vector<double> scores = {1.0, std::nan(""), -2.0};
  SanitizeScores(scores);
  EXPECT_EQ(scores, (std::vector<double>{1.0, std::numeric_limits<double>::infinity(), -2.0}));
}

}  // namespace
}  // namespace mbtrack
