#include "mbtrack/observe/hand_selection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace mbtrack {
namespace {

// A frame drawn from metric shapes (this layer has no renderer): each shape says, for a point
// (X, Y) of the plane at its depth, whether it covers it and at which depth.
struct Scene {
  Camera camera;
  Image<float> depth;
  Image<std::uint8_t> skin;

  Scene() : depth(640, 480, 0.0f), skin(640, 480, 0) {}

  // Draws a shape whose surface lies near depth z0: pixel (u, v) is tested at (X, Y) on the
  // plane z = z0; `depth_at` gives the surface depth there; nearer surfaces win.
  void Draw(double z0, const std::function<bool(double, double)>& inside,
            const std::function<double(double, double)>& depth_at, bool is_skin) {
    const Intrinsics& k = camera.intrinsics;
    for (int v = 0; v < k.height; ++v) {
      for (int u = 0; u < k.width; ++u) {
        const double x = (u - k.cx) * z0 / k.fx, y = (v - k.cy) * z0 / k.fy;
        if (!inside(x, y)) continue;
        const double z = depth_at(x, y);
        if (depth(u, v) > 0 && depth(u, v) <= z) continue;
        depth(u, v) = static_cast<float>(z);
        skin(u, v) = is_skin;
      }
    }
  }
  void Flat(double z0, const std::function<bool(double, double)>& inside, bool is_skin) {
    Draw(
        z0, inside, [z0](double, double) { return z0; }, is_skin);
  }
};

bool InBox(double x, double y, double x0, double y0, double x1, double y1) {
  return x >= x0 && x <= x1 && y >= y0 && y <= y1;
}

// An open hand, fingers up, palm centre at (cx, cy) on the plane z (palm 84 x 96 mm, four
// fingers 17 mm wide and 70-85 mm long, a thumb to the side), with a forearm (58 mm wide at the
// wrist, 80 at the elbow, 250 mm long) going down and back when `forearm`.
void DrawHand(Scene* s, double cx, double cy, double z, bool forearm) {
  const double top = cy - 48, bottom = cy + 48;
  s->Flat(
      z, [=](double x, double y) { return InBox(x, y, cx - 42, top, cx + 42, bottom); }, true);
  const double finger_x[4] = {-31, -11, 9, 29}, finger_len[4] = {70, 85, 80, 62};
  for (int f = 0; f < 4; ++f) {
    s->Flat(
        z,
        [=](double x, double y) {
          return InBox(x, y, cx + finger_x[f] - 8.5, top - finger_len[f], cx + finger_x[f] + 8.5, top + 1);
        },
        true);
  }
  s->Flat(
      z, [=](double x, double y) { return InBox(x, y, cx + 42, cy - 5, cx + 95, cy + 13); }, true);  // thumb
  if (forearm) {
    const double back = std::tan(35 * 3.14159265 / 180);  // mm of depth per mm down
    s->Draw(
        z,
        [=](double x, double y) {
          if (y < bottom - 2 || y > bottom + 250 * std::cos(0.61)) return false;
          const double half = 29 + 11 * (y - bottom) / 205;
          return std::abs(x - cx) <= half;
        },
        [=](double, double y) { return z + std::max(0.0, y - bottom) * back; }, true);
  }
}

// A face (ellipse 150 x 200 mm, an ellipsoidal bump 90 mm deep), a neck and a torso (clothes).
void DrawPerson(Scene* s, double fx, double fy, double fz) {
  s->Draw(
      fz,
      [=](double x, double y) {
        const double a = (x - fx) / 75, b = (y - fy) / 100;
        return a * a + b * b <= 1;
      },
      [=](double x, double y) {
        const double a = (x - fx) / 75, b = (y - fy) / 100;
        return fz + 90 - 90 * std::sqrt(std::max(0.0, 1 - a * a - b * b));
      },
      true);
  s->Flat(
      fz + 50, [=](double x, double y) { return InBox(x, y, fx - 55, fy + 60, fx + 55, fy + 190); }, true);
  s->Flat(
      fz + 70, [=](double x, double y) { return InBox(x, y, fx - 190, fy + 180, fx + 190, fy + 900); }, false);
  s->Flat(
      fz + 1200, [](double, double) { return true; }, false);  // the wall
}

TEST(HandSelection, ChoosesTheHandInFrontOfTheFaceAndCutsTheForearm) {
  Scene s;
  DrawPerson(&s, 80, -120, 950);
  DrawHand(&s, -90, -40, 620, true);
  HandSelectionOptions o;
  o.keep_rejected = true;
  const std::vector<HandCandidate> c = SelectHandCandidates(s.depth, &s.skin, s.camera, o);
  ASSERT_FALSE(c.empty());
  const HandCandidate& hand = c[0];
  EXPECT_TRUE(hand.forearm_cut) << hand.Describe();
  EXPECT_GE(hand.score, o.min_score) << hand.Describe();
  // The palm centre lies 12 mm behind the palm's surface.
  EXPECT_LT((hand.palm_mm - Eigen::Vector3d(-90, -40, 632)).norm(), 20.0) << hand.Describe();
  EXPECT_LT(hand.box[3], s.camera.ProjectCam({0, 20, 620}).y()) << "the forearm was not cut away";
  EXPECT_EQ(hand.mask.width(), 640);
  // The face is a candidate but rejected: too big a palm circle, no fingers.
  bool face_seen = false;
  for (size_t i = 1; i < c.size(); ++i) {
    if (std::abs(c[i].median_depth_mm - 930) < 60 && c[i].area_mm2 > 15000) {
      face_seen = true;
      EXPECT_LT(c[i].score, o.min_score) << c[i].Describe();
      EXPECT_GT(c[i].palm_radius_mm, 60) << c[i].Describe();
    }
  }
  EXPECT_TRUE(face_seen);
  // Without keep_rejected only the hand comes back.
  o.keep_rejected = false;
  EXPECT_EQ(SelectHandCandidates(s.depth, &s.skin, s.camera, o).size(), 1u);
}

TEST(HandSelection, HandBesideTheFaceAtTheSameDepth) {
  Scene s;
  DrawPerson(&s, 120, -60, 700);
  DrawHand(&s, -150, -80, 700, true);
  const std::vector<HandCandidate> c = SelectHandCandidates(s.depth, &s.skin, s.camera, {});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_LT((c[0].palm_mm - Eigen::Vector3d(-150, -80, 712)).norm(), 20.0) << c[0].Describe();
}

TEST(HandSelection, NoHandNoCandidate) {
  Scene s;
  DrawPerson(&s, 0, -100, 800);
  EXPECT_TRUE(SelectHandCandidates(s.depth, &s.skin, s.camera, {}).empty());
  // Depth alone: the face, neck and torso are not a hand either.
  EXPECT_TRUE(SelectHandCandidates(s.depth, nullptr, s.camera, {}).empty());
}

TEST(HandSelection, DepthAloneFindsTheHandHeldInFront) {
  Scene s;
  DrawPerson(&s, 80, -120, 950);
  DrawHand(&s, -90, -40, 620, true);
  const std::vector<HandCandidate> c = SelectHandCandidates(s.depth, nullptr, s.camera, {});
  ASSERT_FALSE(c.empty());
  EXPECT_LT((c[0].palm_mm - Eigen::Vector3d(-90, -40, 632)).norm(), 25.0) << c[0].Describe();
}

TEST(HandSelection, HandOnlyFrameIsAcceptedWithoutACut) {
  Scene s;
  DrawHand(&s, 30, 10, 550, false);
  const std::vector<HandCandidate> c = SelectHandCandidates(s.depth, &s.skin, s.camera, {});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_FALSE(c[0].forearm_cut);
  EXPECT_GT(c[0].fingers, 1) << c[0].Describe();
  EXPECT_NEAR(c[0].width_mm, 80, 25) << c[0].Describe();
  EXPECT_LT((c[0].palm_mm - Eigen::Vector3d(30, 10, 562)).norm(), 25.0) << c[0].Describe();
}

TEST(HandSelection, HintsRestrictAndOrder) {
  Scene s;
  DrawHand(&s, -150, 0, 800, false);
  DrawHand(&s, 150, 0, 600, false);
  HandSelectionOptions o;
  std::vector<HandCandidate> c = SelectHandCandidates(s.depth, &s.skin, s.camera, o);
  ASSERT_EQ(c.size(), 2u);
  o.mode = HandSelectionMode::kNearest;
  c = SelectHandCandidates(s.depth, &s.skin, s.camera, o);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c[0].median_depth_mm, 600, 5);
  // A box around the far hand only (x, y, w, h in pixels).
  const Eigen::Vector2d far = s.camera.ProjectCam({-150, 0, 800});
  o.init_box = std::array<double, 4>{far.x() - 90, far.y() - 130, 180, 200};
  c = SelectHandCandidates(s.depth, &s.skin, s.camera, o);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].median_depth_mm, 800, 5);
  o.init_box = std::array<double, 4>{0, 0, 0, 10};
  EXPECT_FALSE(o.Validate().empty());
}

TEST(HandSelection, EmptyAndBadInput) {
  const Camera camera;
  const Image<float> empty(640, 480, 0.0f);
  const Image<std::uint8_t> skin(640, 480, 1);
  EXPECT_TRUE(SelectHandCandidates(empty, nullptr, camera, {}).empty());
  EXPECT_TRUE(SelectHandCandidates(empty, &skin, camera, {}).empty());
  const Image<float> nan_depth(640, 480, std::nanf(""));
  EXPECT_TRUE(SelectHandCandidates(nan_depth, nullptr, camera, {}).empty());
  EXPECT_THROW(SelectHandCandidates(Image<float>(320, 240, 0.0f), nullptr, camera, {}), std::invalid_argument);
  const Image<std::uint8_t> small_skin(10, 10, 0);
  EXPECT_THROW(SelectHandCandidates(empty, &small_skin, camera, {}), std::invalid_argument);
  HandSelectionOptions o;
  o.min_score = 2;
  EXPECT_NE(o.Validate().find("min_score"), std::string::npos);
  EXPECT_THROW(SelectHandCandidates(empty, nullptr, camera, o), std::invalid_argument);
}

}  // namespace
}  // namespace mbtrack
