#include "mbtrack/render/tile_renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <span>
#include <vector>

#include "mbtrack/core/simd.h"
#include "mbtrack/model/hand_pose_sampling.h"
#include "mbtrack/model/object_model.h"
#include "mbtrack/render/reference_renderer.h"
#include "row_spans.h"

namespace mbtrack {
namespace {

Camera TestCamera(int size) {
  Camera c;
  c.intrinsics = {size, size, 1.2 * size, 1.2 * size, 0.5 * (size - 1), 0.5 * (size - 1)};
  return c;
}

// An object of `shape` with a random orientation and sizes (15-60 mm), its centre within
// `offset_mm` of the hand's root position (hand_params[0..2]).
Primitive RandomObjectNear(Rng& rng, ObjectShape shape, std::span<const double> hand_params, double offset_mm) {
  ObjectDecoder object(shape);
  const Eigen::Quaterniond q = RandomRotation(rng);
  std::vector<double> op;
  for (int i = 0; i < 3; ++i) op.push_back(hand_params[i] + rng.Uniform(-offset_mm, offset_mm));
  op.insert(op.end(), {q.w(), q.x(), q.y(), q.z()});
  for (int i = 0; i < object.num_shape_params(); ++i) op.push_back(rng.Uniform(15, 60));
  Primitive out;
  object.Decode(op, {&out, 1});
  return out;
}

std::vector<std::uint32_t> Render(std::span<const Primitive> prims, const Camera& camera) {
  std::vector<std::uint32_t> keys(camera.intrinsics.width * camera.intrinsics.height);
  RenderTile(prims, camera, keys);
  return keys;
}

TEST(TileRenderer, SphereDepthAtItsCentreIsTheNearPoint) {
  Primitive sphere;
  sphere.world_from_unit = Eigen::Translation3d(0, 0, 500) * Eigen::Scaling(20.0);
  sphere.label = 7;
  const Camera cam = TestCamera(65);  // the centre pixel (32, 32) looks down the axis
  const auto keys = Render({&sphere, 1}, cam);
  EXPECT_NEAR(KeyDepth(keys[32 * 65 + 32]), 480.0, 0.02);
  EXPECT_EQ(KeyLabel(keys[32 * 65 + 32]), 7);
  EXPECT_EQ(keys[0], kBackgroundKey);
}

TEST(TileRenderer, CappedCylinderSeenAlongItsAxisShowsItsCap) {
  ObjectDecoder cylinder(ObjectShape::kCylinder);
  const std::vector<double> p = {0, 0, 600, 1, 0, 0, 0, 30, 100};  // axis along camera z
  Primitive prim;
  cylinder.Decode(p, {&prim, 1});
  const auto keys = Render({&prim, 1}, TestCamera(65));
  EXPECT_NEAR(KeyDepth(keys[32 * 65 + 32]), 550.0, 0.02);
  EXPECT_EQ(KeyLabel(keys[32 * 65 + 32]), cylinder.Labels()[0].label);
}

TEST(TileRenderer, BoxFaceDepth) {
  ObjectDecoder box(ObjectShape::kCuboid);
  const std::vector<double> p = {0, 0, 400, 1, 0, 0, 0, 50, 50, 60};
  Primitive prim;
  box.Decode(p, {&prim, 1});
  const auto keys = Render({&prim, 1}, TestCamera(33));
  EXPECT_NEAR(KeyDepth(keys[16 * 33 + 16]), 370.0, 0.02);
}

TEST(TileRenderer, PrimitivesBehindOrAcrossTheNearPlaneAreSkipped) {
  Primitive sphere;
  sphere.world_from_unit = Eigen::Translation3d(0, 0, 5) * Eigen::Scaling(20.0);
  PreparedPrimitive prepared;
  EXPECT_FALSE(PreparePrimitive(sphere, TestCamera(32), &prepared));
  sphere.world_from_unit = Eigen::Translation3d(0, 0, -500) * Eigen::Scaling(20.0);
  EXPECT_FALSE(PreparePrimitive(sphere, TestCamera(32), &prepared));
}

TEST(TileRenderer, ProjectedBoxIsTightForASphere) {
  Primitive sphere;
  sphere.world_from_unit = Eigen::Translation3d(100, 0, 1000) * Eigen::Scaling(50.0);
  Camera cam = TestCamera(100);
  double box[4];
  ASSERT_TRUE(ProjectedBox(sphere, cam, box));
  // Tangent lines from the camera centre: angle asin(r / d) around the centre direction.
  const double d = std::hypot(100.0, 1000.0);
  const double centre = std::atan2(100.0, 1000.0), half = std::asin(50.0 / d);
  const double f = cam.intrinsics.fx, c = cam.intrinsics.cx;
  EXPECT_NEAR(box[0], c + f * std::tan(centre - half), 1e-6);
  EXPECT_NEAR(box[2], c + f * std::tan(centre + half), 1e-6);
}

// The acceptance test of the renderer: random valid hand poses (and objects), random cameras
// zoomed on the hand, compared pixel by pixel with the double-precision brute-force reference.
TEST(TileRenderer, MatchesTheReferenceOnRandomPosesAndCameras) {
  Rng rng(2026);
  HandDecoder hand{HandModel()};
  std::int64_t pixels = 0, label_mismatch = 0, depth_checked = 0;
  double max_depth_err = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Side side = trial % 2 ? Side::kLeft : Side::kRight;
    HandDecoder decoder{HandModel(HandSpec::Default(), side)};
    const double z = rng.Uniform(300, 2500);
    const auto params = RandomHandPose(rng, {rng.Uniform(-0.3, 0.3) * z, rng.Uniform(-0.3, 0.3) * z, z});
    std::vector<Primitive> prims(kHandPrimitives);
    decoder.Decode(params, prims);
    if (trial % 3 == 0) {  // add an object near the hand
      prims.push_back(RandomObjectNear(rng, static_cast<ObjectShape>(trial / 3 % 3), params, 60));
    }
    Camera camera;
    camera.intrinsics = {
        640, 480, rng.Uniform(450, 1100), rng.Uniform(450, 1100), rng.Uniform(300, 340), rng.Uniform(220, 260)};
    double box[4];
    ASSERT_TRUE(ProjectedBox(prims, camera, box));
    const int tile = std::vector<int>{24, 48, 64, 96}[trial % 4];
    const Camera tile_camera = ZoomToRoi(camera, SquareRoiAround(box[0], box[1], box[2], box[3], 0.05), tile, tile);
    const auto keys = Render(prims, tile_camera);
    const ReferenceRendering ref = RenderReference(prims, tile_camera);
    for (int y = 0; y < tile; ++y) {
      for (int x = 0; x < tile; ++x) {
        const std::uint32_t key = keys[y * tile + x];
        ++pixels;
        if (KeyLabel(key) != ref.label(x, y)) {
          ++label_mismatch;
          continue;
        }
        if (ref.label(x, y) == 0) continue;
        ++depth_checked;
        max_depth_err = std::max(max_depth_err, std::abs(KeyDepth(key) - ref.depth(x, y)));
      }
    }
  }
  const double agreement = 1.0 - double(label_mismatch) / pixels;
  // Measured (Release, x86-64 baseline): 0.999905 and 0.0012 mm.
  EXPECT_GE(agreement, 0.9997) << label_mismatch << " of " << pixels << " labels differ";
  EXPECT_GT(depth_checked, pixels / 5);  // the hand fills its tiles
  EXPECT_LE(max_depth_err, 0.005);
  RecordProperty("label_agreement", std::to_string(agreement));
  RecordProperty("max_depth_error_mm", std::to_string(max_depth_err));
  std::printf("label agreement %.6f (%lld of %lld differ), max depth error %.4f mm\n", agreement,
              static_cast<long long>(label_mismatch), static_cast<long long>(pixels), max_depth_err);
}

// Compares with the reference pixel by pixel; accumulates label mismatches and depth errors.
struct ReferenceComparison {
  std::int64_t pixels = 0, label_mismatch = 0, depth_checked = 0;
  double max_depth_err = 0;
  void Add(std::span<const Primitive> prims, const Camera& tile_camera) {
    const int w = tile_camera.intrinsics.width, h = tile_camera.intrinsics.height;
    const auto keys = Render(prims, tile_camera);
    const ReferenceRendering ref = RenderReference(prims, tile_camera);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::uint32_t key = keys[y * w + x];
        ++pixels;
        if (KeyLabel(key) != ref.label(x, y)) {
          ++label_mismatch;
          continue;
        }
        if (ref.label(x, y) == 0) continue;
        ++depth_checked;
        max_depth_err = std::max(max_depth_err, std::abs(KeyDepth(key) - ref.depth(x, y)));
      }
    }
  }
  double agreement() const { return 1.0 - double(label_mismatch) / std::max<std::int64_t>(pixels, 1); }
};

// A camera with a random orientation and position that sees `p_in_world` at `p_in_cam`.
Camera RandomExtrinsics(Rng& rng, const Eigen::Vector3d& p_in_world, const Eigen::Vector3d& p_in_cam) {
  Camera camera;
  camera.intrinsics = {
      640, 480, rng.Uniform(450, 1100), rng.Uniform(450, 1100), rng.Uniform(300, 340), rng.Uniform(220, 260)};
  const Eigen::Quaterniond q = RandomRotation(rng);
  camera.cam_from_world = Eigen::Translation3d(p_in_cam) * q * Eigen::Translation3d(-p_in_world);
  return camera;
}

// Random extrinsics (not only identity) and hands a few millimetres in front of the near plane,
// with thresholds near what is measured (issue 14): float precision of the per-pixel
// polynomials is the risk close to the camera and far from the world origin.
TEST(TileRenderer, MatchesTheReferenceWithRandomExtrinsicsAndNearTheNearPlane) {
  Rng rng(77);
  ReferenceComparison far, near;
  int near_primitives = 0;
  for (int trial = 0; trial < 48; ++trial) {
    const bool close = trial % 2 == 1;
    HandDecoder decoder{HandModel(HandSpec::Default(), trial % 4 < 2 ? Side::kRight : Side::kLeft)};
    const Eigen::Vector3d palm_in_world(rng.Uniform(-800, 800), rng.Uniform(-800, 800), rng.Uniform(-800, 800));
    const auto params = RandomHandPose(rng, palm_in_world);
    std::vector<Primitive> prims(kHandPrimitives);
    decoder.Decode(params, prims);
    const double z = close ? rng.Uniform(45, 90) : rng.Uniform(300, 2000);
    const Camera camera =
        RandomExtrinsics(rng, palm_in_world, {rng.Uniform(-0.2, 0.2) * z, rng.Uniform(-0.2, 0.2) * z, z});
    // Both renderers draw only primitives entirely in front of the near plane (the tile
    // renderer skips the others by design); count those within 5 mm of it.
    Camera shifted = camera;
    shifted.cam_from_world = Eigen::Translation3d(0, 0, -(5 - kNearPlaneMm)) * camera.cam_from_world;
    std::vector<Primitive> kept;
    for (const Primitive& p : prims) {
      if (!EntirelyInFront(p, camera)) continue;
      kept.push_back(p);
      near_primitives += !EntirelyInFront(p, shifted);
    }
    double box[4];
    if (kept.empty() || !ProjectedBox(kept, camera, box)) continue;
    const int tile = std::vector<int>{32, 48, 64, 96}[trial / 2 % 4];
    const Camera tile_camera = ZoomToRoi(camera, SquareRoiAround(box[0], box[1], box[2], box[3], 0.05), tile, tile);
    (close ? near : far).Add(kept, tile_camera);
  }
  std::printf("random extrinsics: label agreement %.6f (%lld of %lld), max depth error %.5f mm\n", far.agreement(),
              static_cast<long long>(far.label_mismatch), static_cast<long long>(far.pixels), far.max_depth_err);
  std::printf(
      "near plane (%d primitives within 5 mm): label agreement %.6f (%lld of %lld), max depth "
      "error %.5f mm\n",
      near_primitives, near.agreement(), static_cast<long long>(near.label_mismatch),
      static_cast<long long>(near.pixels), near.max_depth_err);
  EXPECT_GT(near_primitives, 0);
  EXPECT_GT(far.depth_checked, far.pixels / 5);
  EXPECT_GT(near.depth_checked, near.pixels / 10);
  // Measured (Release, x86-64 baseline): 0.99994 and 0.0012 mm; 0.99979 and 0.0015 mm near the
  // plane. The bounds leave room for other compilers and FMA, not for a regression.
  EXPECT_GE(far.agreement(), 0.9998);
  EXPECT_LE(far.max_depth_err, 0.005);
  EXPECT_GE(near.agreement(), 0.9995);
  EXPECT_LE(near.max_depth_err, 0.005);
}

// A random hand (left on odd trials) 300-1500 mm from TestCamera(480), with an object on even
// trials (for the box kernel and the occlusions), and a tile x tile camera zoomed on it.
struct TileScene {
  std::vector<Primitive> prims;
  Camera tile_camera;
};
TileScene RandomHandTileScene(Rng& rng, int trial, int tile) {
  HandDecoder decoder{HandModel(HandSpec::Default(), trial % 2 ? Side::kLeft : Side::kRight)};
  const double z = rng.Uniform(300, 1500);
  const auto params = RandomHandPose(rng, {rng.Uniform(-0.3, 0.3) * z, rng.Uniform(-0.3, 0.3) * z, z});
  TileScene scene{std::vector<Primitive>(kHandPrimitives), {}};
  decoder.Decode(params, scene.prims);
  if (trial % 2 == 0) scene.prims.push_back(RandomObjectNear(rng, static_cast<ObjectShape>(trial / 2 % 3), params, 50));
  const Camera camera = TestCamera(480);
  double box[4];
  EXPECT_TRUE(ProjectedBox(scene.prims, camera, box));
  scene.tile_camera = ZoomToRoi(camera, SquareRoiAround(box[0], box[1], box[2], box[3], 0.05), tile, tile);
  return scene;
}

// The 16-pixel chunks (AVX-512) test more pixels per row than the 8-pixel ones but must draw
// the same tile bit for bit: the trackers' poses may not depend on the CPU they run on.
TEST(TileRenderer, SixteenPixelChunksDrawTheSameTilesAsEight) {
  EXPECT_TRUE(RasterChunkAvailable(RasterChunk::k8));
  if (!RasterChunkAvailable(RasterChunk::k16)) {
    PreparedPrimitive p{};
    p.kind = PrimitiveKind::kEllipsoid;
    std::uint32_t key = kBackgroundKey;
    EXPECT_THROW(RasterizePrimitive(p, 1, &key, RasterChunk::k16), std::invalid_argument);
    GTEST_SKIP() << "no AVX-512 on this CPU or build";
  }
  Rng rng(77);
  std::int64_t tests8 = 0, tests16 = 0, hand_pixels = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const int tile = std::vector<int>{12, 16, 20, 32, 45, 64, 96}[trial % 7];
    const TileScene scene = RandomHandTileScene(rng, trial, tile);
    const auto& [prims, tile_camera] = scene;
    std::vector<std::uint32_t> keys8(tile * tile), keys16(tile * tile);
    tests8 += RenderTile(prims, tile_camera, keys8, RasterChunk::k8);
    tests16 += RenderTile(prims, tile_camera, keys16, RasterChunk::k16);
    ASSERT_EQ(keys8, keys16) << "trial " << trial << ", tile " << tile;
    hand_pixels += std::count_if(keys8.begin(), keys8.end(), [](std::uint32_t k) { return k != kBackgroundKey; });
  }
  EXPECT_GT(hand_pixels, 0);
  EXPECT_GT(tests16, tests8);  // whole 16-pixel chunks
}

// RenderTile draws a tile's primitives in one pass, each one's first row spans computed while
// the previous one is drawn; RasterizePrimitive draws one alone. Same tiles, bit for bit, with
// either chunk width, also for primitives taller than one block of spans (kSpanRows rows).
TEST(TileRenderer, RenderTileDrawsWhatItsPrimitivesDrawOneByOne) {
  Rng rng(31);
  int tall = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int tile = std::vector<int>{16, 40, 64, 160, 250}[trial % 5];
    const TileScene scene = RandomHandTileScene(rng, trial, tile);
    const auto& [prims, tile_camera] = scene;
    std::vector<PreparedPrimitive> prepared(prims.size());
    const int n = PreparePrimitives(prims, tile_camera, prepared);
    for (const RasterChunk chunk : {RasterChunk::k8, RasterChunk::k16}) {
      if (!RasterChunkAvailable(chunk)) continue;
      std::vector<std::uint32_t> together(tile * tile), one_by_one(tile * tile, kBackgroundKey);
      const std::int64_t tests = RenderTile(prims, tile_camera, together, chunk);
      std::int64_t tests_one_by_one = 0;
      for (int i = 0; i < n; ++i) {
        tests_one_by_one += RasterizePrimitive(prepared[i], tile, one_by_one.data(), chunk);
        tall += chunk == RasterChunk::k8 && prepared[i].y1 - prepared[i].y0 + 1 > render_internal::kSpanRows;
      }
      ASSERT_EQ(together, one_by_one) << "trial " << trial << ", tile " << tile;
      EXPECT_EQ(tests, tests_one_by_one);
    }
  }
  EXPECT_GT(tall, 10);  // primitives over several blocks of spans
}

// The rows RenderTile says it drew in hold every key it drew (a comparison skips the others),
// and are the union of the primitives' boxes' rows: hands filling a part of the tile, cut by
// its edges, or out of view.
TEST(TileRenderer, DrawnRowsHoldEveryDrawnKey) {
  Rng rng(5);
  int partial = 0, empty = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int tile = std::vector<int>{16, 40, 64, 100}[trial % 4];
    TileScene scene = RandomHandTileScene(rng, trial, tile);
    // Zoom out and shift the view: the hand covers some rows, is cut, or leaves the tile.
    Roi roi;
    roi.width = roi.height = tile * rng.Uniform(0.5, 4);
    roi.x0 = 0.5 * (tile - roi.width) + rng.Uniform(-0.7, 0.7) * roi.width;
    roi.y0 = 0.5 * (tile - roi.height) + rng.Uniform(-0.7, 0.7) * roi.height;
    const Camera wide = ZoomToRoi(scene.tile_camera, roi, tile, tile);
    for (const RasterChunk chunk : {RasterChunk::k8, RasterChunk::k16}) {
      if (!RasterChunkAvailable(chunk)) continue;
      std::vector<std::uint32_t> keys(tile * tile);
      TileRows rows;
      RenderTile(scene.prims, wide, keys, chunk, &rows);
      std::vector<PreparedPrimitive> prepared(scene.prims.size());
      const int n = PreparePrimitives(scene.prims, wide, prepared);
      TileRows boxes{tile, -1};
      for (int i = 0; i < n; ++i) {
        boxes.first = std::min(boxes.first, prepared[i].y0);
        boxes.last = std::max(boxes.last, prepared[i].y1);
      }
      EXPECT_EQ(rows.first, boxes.first);
      EXPECT_EQ(rows.last, boxes.last);
      for (int y = 0; y < tile; ++y) {
        if (y >= rows.first && y <= rows.last) continue;
        for (int x = 0; x < tile; ++x) ASSERT_EQ(keys[y * tile + x], kBackgroundKey) << trial << " " << y;
      }
      partial += !rows.empty() && (rows.first > 0 || rows.last < tile - 1);
      empty += rows.empty();
    }
  }
  EXPECT_GT(partial, 10);
  EXPECT_GT(empty, 0);
}

// Field by field (the struct has padding), floats compared as bits.
bool SameBits(const PreparedPrimitive& a, const PreparedPrimitive& b) {
  auto same = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof(x)) == 0; };
  return a.kind == b.kind && a.capped == b.capped && a.label == b.label && a.x0 == b.x0 && a.y0 == b.y0 &&
         a.x1 == b.x1 && a.y1 == b.y1 && same(a.disc, b.disc) && same(a.a, b.a) && same(a.b, b.b) &&
         same(a.dir, b.dir) && same(a.c, b.c) && same(a.origin, b.origin) && same(a.taper_sq, b.taper_sq);
}

// The batched set-up (eight primitives of a kind per vector register) gives every primitive
// exactly PreparePrimitive's result, bit for bit, whatever the lane it lands in: hands with and
// without objects, random extrinsics, primitives behind the camera, across the near plane and
// off the tile among them.
TEST(TileRenderer, BatchedSetUpIsBitIdenticalToOneAtATime) {
  Rng rng(5);
  int drawn = 0, skipped = 0;
  for (int trial = 0; trial < 200; ++trial) {
    HandDecoder decoder{HandModel(HandSpec::Default(), trial % 2 ? Side::kLeft : Side::kRight)};
    const Eigen::Vector3d palm(rng.Uniform(-500, 500), rng.Uniform(-500, 500), rng.Uniform(-500, 500));
    const auto params = RandomHandPose(rng, palm);
    std::vector<Primitive> prims(kHandPrimitives);
    decoder.Decode(params, prims);
    for (int k = 0; k < trial % 4; ++k) {
      prims.push_back(RandomObjectNear(rng, static_cast<ObjectShape>(k % 3), params, 80));
      prims.back().label = static_cast<std::uint8_t>(kNonSkinLabelBit | (1 + k));
    }
    const double z = rng.Uniform(30, 1500);  // close ones cross the near plane
    Camera tile_camera = RandomExtrinsics(rng, palm, {rng.Uniform(-0.4, 0.4) * z, rng.Uniform(-0.4, 0.4) * z, z});
    const int tile = std::vector<int>{16, 32, 64, 100}[trial % 4];
    tile_camera.intrinsics = {tile,
                              tile,
                              rng.Uniform(0.5, 3) * tile,
                              rng.Uniform(0.5, 3) * tile,
                              rng.Uniform(-0.5, 1.5) * tile,
                              rng.Uniform(-0.5, 1.5) * tile};
    std::vector<PreparedPrimitive> batched(prims.size());
    const int n = PreparePrimitives(prims, tile_camera, batched);
    std::vector<PreparedPrimitive> single;
    for (const Primitive& p : prims) {
      PreparedPrimitive one;
      if (PreparePrimitive(p, tile_camera, &one)) single.push_back(one);
    }
    ASSERT_EQ(n, static_cast<int>(single.size())) << "trial " << trial;
    drawn += n;
    skipped += static_cast<int>(prims.size()) - n;
    // Labels are unique: match the (kind-grouped) batched output to the one-at-a-time one.
    for (const PreparedPrimitive& b : std::span(batched).first(n)) {
      const auto one = std::find_if(single.begin(), single.end(), [&](const auto& s) { return s.label == b.label; });
      ASSERT_NE(one, single.end());
      EXPECT_TRUE(SameBits(b, *one)) << "trial " << trial << ", label " << int(b.label);
    }
  }
  EXPECT_GT(drawn, 1000);
  EXPECT_GT(skipped, 100);
  std::vector<PreparedPrimitive> too_small(1);
  EXPECT_THROW(PreparePrimitives(std::vector<Primitive>(2), TestCamera(16), too_small), std::invalid_argument);
}

}  // namespace
}  // namespace mbtrack

namespace mbtrack {
namespace {

struct SpanCase {
  PreparedPrimitive::Quadratic disc;
  int v0, rows, n;
};

struct SpanCheck {
  int uncovered = 0;  // pixels the rasterizer's test would draw that no block span holds
  int moved = 0;      // rows whose spans and the reference's differ in more than one pixel
};

// Both span computations, in a cloned function so that on this CPU they run compiled as the
// rasterizers are (the vector ISA, multiply-add contraction).
MBTRACK_SIMD_CLONES
SpanCheck CheckBlockSpans(const SpanCase& c) {
  render_internal::RowSpanBlock block;
  render_internal::BlockRowSpans(c.disc, c.v0, c.rows, c.n, &block);
  SpanCheck check;
  for (int r = 0; r < c.rows; ++r) {
    const float v = float(c.v0 + r);
    const float d2 = c.disc.xx, d1 = c.disc.xy * v + c.disc.x, d0 = (c.disc.yy * v + c.disc.y) * v + c.disc.c;
    const int spans[4] = {block.lo0[r], block.hi0[r], block.lo1[r], block.hi1[r]};
    int ref[4] = {0, -1, 0, -1};
    const int ref_count = render_internal::RowSpans(d2, d1, d0, c.n, ref);
    auto in = [](int u, int count, const int ends[4]) {  // ends: lo, hi of each span
      bool inside = false;
      for (int s = 0; s < count; ++s) inside |= u >= ends[2 * s] && u <= ends[2 * s + 1];
      return inside;
    };
    int differing = 0;
    for (int u = 0; u < c.n; ++u) {
      const float disc = (d2 * float(u) + d1) * float(u) + d0;  // the rasterizers' per-pixel test
      const bool inside = in(u, block.count[r], spans);
      check.uncovered += disc >= 0.0f && !inside;
      differing += inside != in(u, ref_count, ref);
    }
    check.moved += differing > 1;
  }
  return check;
}

// The rasterizers' block pass against the one-row reference, on fresh random discriminants:
// ellipses and hyperbola-like rows (d2 of either sign), rows with no root, degenerate ones
// (d2 = 0, overflowing coefficients), spans off either side of the box, boxes 1-100 wide. The
// vector loop may contract its multiply-adds unlike the scalar code, which moves a root by a
// rounding and a span end by a pixel (about once in 10^6 rows): the one-pixel margin of the
// spans is for that. So every pixel the per-pixel test draws must lie in a span, and the spans
// must be the reference's to within that pixel at each end.
TEST(RowSpans, BlockPassMatchesTheOneRowReference) {
  Rng rng(static_cast<std::uint64_t>(::testing::UnitTest::GetInstance()->random_seed()) + 17);
  int rows = 0;
  SpanCheck total;
  for (int trial = 0; trial < 20000; ++trial) {
    SpanCase c;
    const int n = 1 + static_cast<int>(rng.UniformInt(100));
    const float centre = static_cast<float>(rng.Uniform(-0.5 * n, 1.5 * n));
    const float radius = static_cast<float>(rng.Uniform(0.2, n));
    const float scale = static_cast<float>(std::exp(rng.Uniform(-8, 8)));
    const int kind = static_cast<int>(rng.UniformInt(6));
    const float sign = kind < 3 ? -1.0f : 1.0f;  // concave (an ellipse's rows) or convex
    // sign * scale * ((u - centre)^2 - radius^2 + slope * v): v shifts and tilts the rows.
    c.disc.xx = kind == 5 ? 0.0f : sign * scale;
    c.disc.x = -2 * centre * sign * scale;
    c.disc.xy = static_cast<float>(rng.Uniform(-1, 1)) * sign * scale;
    c.disc.yy = static_cast<float>(rng.Uniform(-0.2, 0.2)) * sign * scale;
    c.disc.y = static_cast<float>(rng.Uniform(-2, 2)) * sign * scale;
    c.disc.c = (centre * centre - radius * radius) * sign * scale;
    if (kind == 4 && trial % 7 == 0) c.disc.c = 3.0e38f;  // overflowing discriminant
    c.v0 = static_cast<int>(rng.UniformInt(200));
    c.rows = 1 + static_cast<int>(rng.UniformInt(render_internal::kSpanRows));
    c.n = n;
    rows += c.rows;
    const SpanCheck check = CheckBlockSpans(c);
    total.uncovered += check.uncovered;
    total.moved += check.moved;
  }
  EXPECT_EQ(total.uncovered, 0) << "pixels, in " << rows << " rows";
  EXPECT_EQ(total.moved, 0) << "rows of " << rows;
}

}  // namespace
}  // namespace mbtrack
