#include "mbtrack/objective/benchmark_scene.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mbtrack/model/hand_pose_sampling.h"
#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

Eigen::Quaterniond Perturbed(const Eigen::Quaterniond& q, Rng& rng, double sigma_rad) {
  const Eigen::Vector3d w(rng.Normal(0, sigma_rad), rng.Normal(0, sigma_rad),
                          rng.Normal(0, sigma_rad));
  const double angle = w.norm();
  if (angle == 0) return q;
  return (Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle)) * q).normalized();
}

}  // namespace

HandBenchmarkScene MakeHandBenchmarkScene(int tile, int batch, int views, double distance_mm,
                                          std::uint64_t seed, int num_batches) {
  if (tile < 1 || tile > 4096 || batch < 1 || views < 1 || num_batches < 1) {
    throw std::invalid_argument("benchmark scene: tile, batch, views and batches must be >= 1");
  }
  HandBenchmarkScene scene;
  auto decoder = std::make_shared<HandDecoder>(HandModel());
  scene.decoder = decoder;
  Rng rng(seed);
  const Eigen::Vector3d centre(0, 0, distance_mm);
  const auto base = RandomHandPose(rng, centre);
  std::vector<Primitive> prims(kHandPrimitives);
  decoder->Decode(base, prims);
  for (int v = 0; v < views; ++v) {
    // Cameras rotated about the hand's vertical axis through its centre.
    Camera cam;
    const double angle = 2 * std::numbers::pi * v / views;
    cam.cam_from_world = Eigen::Translation3d(centre) *
                         Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()) *
                         Eigen::Translation3d(-centre);
    double box[4];
    if (!ProjectedBox(prims, cam, box)) throw std::runtime_error("benchmark scene: hand not in view");
    const Camera tile_cam =
        ZoomToRoi(cam, SquareRoiAround(box[0], box[1], box[2], box[3], 0.05), tile, tile);
    // The whole hand is skin: o_s is the rendered silhouette (nonzero labels).
    const RenderedImages img = RenderImages(prims, tile_cam);
    scene.tile_cameras.push_back(tile_cam);
    scene.observations.push_back(ObservationTile::FromImages(img.depth_mm, img.labels));
  }
  const Eigen::Quaterniond q0(base[3], base[4], base[5], base[6]);
  scene.batches.resize(num_batches);
  for (auto& b : scene.batches) {
    for (int i = 0; i < batch; ++i) {
      auto p = RandomHandPose(rng, centre + Eigen::Vector3d(rng.Normal(0, 10), rng.Normal(0, 10),
                                                             rng.Normal(0, 10)));
      const Eigen::Quaterniond q = Perturbed(q0, rng, 15 * std::numbers::pi / 180 / std::sqrt(3.0));
      p[3] = q.w();
      p[4] = q.x();
      p[5] = q.y();
      p[6] = q.z();
      b.insert(b.end(), p.begin(), p.end());
    }
  }
  return scene;
}

}  // namespace mbtrack
