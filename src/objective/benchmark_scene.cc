#include "mbtrack/objective/benchmark_scene.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mbtrack/model/composite_decoder.h"
#include "mbtrack/model/hand_pose_sampling.h"
#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

Eigen::Quaterniond Perturbed(const Eigen::Quaterniond& q, Rng& rng, double sigma_rad) {
  const Eigen::Vector3d w(rng.Normal(0, sigma_rad), rng.Normal(0, sigma_rad), rng.Normal(0, sigma_rad));
  const double angle = w.norm();
  if (angle == 0) return q;
  return (Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle)) * q).normalized();
}

}  // namespace

HandBenchmarkScene MakeHandBenchmarkScene(int tile, int batch, int views, double distance_mm, std::uint64_t seed,
                                          int num_batches, int hands) {
  if (tile < 1 || tile > 4096 || batch < 1 || views < 1 || num_batches < 1) {
    throw std::invalid_argument("benchmark scene: tile, batch, views and batches must be >= 1");
  }
  if (hands != 1 && hands != 2) throw std::invalid_argument("benchmark scene: hands must be 1 or 2");
  HandBenchmarkScene scene;
  std::vector<Side> sides = {Side::kRight};
  if (hands == 2) {
    sides = {Side::kLeft, Side::kRight};
    scene.decoder = std::make_shared<CompositeDecoder>(std::vector<std::shared_ptr<const Decoder>>{
        std::make_shared<HandDecoder>(HandModel(HandSpec::Default(), Side::kLeft)),
        std::make_shared<HandDecoder>(HandModel(HandSpec::Default(), Side::kRight))});
  } else {
    scene.decoder = std::make_shared<HandDecoder>(HandModel());
  }
  Rng rng(seed);
  const Eigen::Vector3d centre(0, 0, distance_mm);
  // Hand centres: the single hand at the centre; two hands 70 mm left and right of it.
  std::vector<Eigen::Vector3d> centres = {centre};
  if (hands == 2) centres = {centre + Eigen::Vector3d(70, 0, 0), centre - Eigen::Vector3d(70, 0, 20)};
  std::vector<double> base;
  for (int h = 0; h < hands; ++h) {
    const auto p = RandomHandPose(rng, centres[h]);
    base.insert(base.end(), p.begin(), p.end());
  }
  std::vector<Primitive> prims(scene.decoder->num_primitives());
  scene.decoder->Decode(base, prims);
  for (int v = 0; v < views; ++v) {
    // Cameras rotated about the hand's vertical axis through its centre.
    Camera cam;
    const double angle = 2 * std::numbers::pi * v / views;
    cam.cam_from_world = Eigen::Translation3d(centre) * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()) *
                         Eigen::Translation3d(-centre);
    double box[4];
    if (!ProjectedBox(prims, cam, box)) throw std::runtime_error("benchmark scene: hand not in view");
    const Camera tile_cam = ZoomToRoi(cam, SquareRoiAround(box[0], box[1], box[2], box[3], 0.05), tile, tile);
    // The whole hand is skin: o_s is the rendered silhouette (nonzero labels).
    const RenderedImages img = RenderImages(prims, tile_cam);
    scene.tile_cameras.push_back(tile_cam);
    scene.observations.push_back(ObservationTile::FromImages(img.depth_mm, img.labels));
  }
  scene.batches.resize(num_batches);
  for (auto& b : scene.batches) {
    for (int i = 0; i < batch; ++i) {
      for (int h = 0; h < hands; ++h) {
        const double* b0 = base.data() + h * kHandParams;
        const Eigen::Quaterniond q0(b0[3], b0[4], b0[5], b0[6]);
        auto p =
            RandomHandPose(rng, centres[h] + Eigen::Vector3d(rng.Normal(0, 10), rng.Normal(0, 10), rng.Normal(0, 10)));
        const Eigen::Quaterniond q = Perturbed(q0, rng, 15 * std::numbers::pi / 180 / std::sqrt(3.0));
        p[3] = q.w();
        p[4] = q.x();
        p[5] = q.y();
        p[6] = q.z();
        b.insert(b.end(), p.begin(), p.end());
      }
    }
  }
  return scene;
}

}  // namespace mbtrack
