#include "mbtrack/apps/render_commands.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "mbtrack/apps/cli.h"
#include "mbtrack/io/image_io.h"
#include "mbtrack/io/json_io.h"
#include "mbtrack/objective/benchmark_scene.h"
#include "mbtrack/objective/hypothesis_evaluator.h"
#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

RenderedImages RenderFull(const Decoder& decoder, std::span<const double> params, const Camera& camera) {
  std::vector<Primitive> prims(decoder.num_primitives());
  decoder.Decode(params, prims);
  return RenderImages(prims, camera);
}

}  // namespace

std::string RunRender(const RenderOptions& options) {
  const HandPoseFile pose = ParseHandPose(ReadJsonFile(options.pose_path), options.pose_path);
  const Camera camera = ParseCamera(ReadJsonFile(options.camera_path), options.camera_path);
  const HandSpec spec = options.spec_path.empty() ? HandSpec::Default()
                                                  : ParseHandSpec(ReadJsonFile(options.spec_path), options.spec_path);
  const HandDecoder decoder{HandModel(spec, pose.side)};
  const RenderedImages img = RenderFull(decoder, pose.params, camera);
  WriteDepthPng(options.depth_path, img.depth_mm);
  if (!options.labels_path.empty()) {
    WriteLabelPng(options.labels_path, img.labels, LabelPalette(decoder.Labels()));
  }
  std::int64_t hand = 0;
  for (std::uint8_t l : img.labels.pixels()) hand += l != 0;
  std::ostringstream s;
  s << "rendered " << hand << " hand pixels into " << options.depth_path;
  if (!options.labels_path.empty()) s << " and " << options.labels_path;
  if (hand == 0) s << " (warning: the hand is not in view of the camera)";
  return s.str();
}

std::string BenchRenderOptions::Validate() const {
  if (tile < 16 || tile > 256) return "--tile must be in [16, 256], got " + std::to_string(tile);
  if (batch < 1 || batch > 4096) return "--batch must be in [1, 4096]";
  if (threads < 0 || threads > 256) return "--threads must be in [0, 256] (0 = all cores)";
  if (views < 1 || views > 16) return "--views must be in [1, 16]";
  if (!(seconds > 0 && seconds <= 600)) return "--seconds must be in (0, 600]";
  if (batches < 0) return "--batches must be >= 0";
  if (hands != 1 && hands != 2) return "--hands must be 1 or 2";
  if (!(distance_mm >= 200 && distance_mm <= 5000)) return "--distance-mm must be in [200, 5000]";
  return {};
}

std::string BenchRenderResult::Report() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "hypotheses: %lld\nmicroseconds_per_batch: %.1f\npixel_tests_per_hypothesis_view: "
                "%.0f\nhand_pixels_per_tile: %.0f\nraster_chunk_pixels: %d\nhypotheses_per_second: %.0f",
                static_cast<long long>(hypotheses), microseconds_per_batch, pixel_tests_per_hypothesis,
                hand_pixels_per_tile, RasterChunkAvailable(RasterChunk::k16) ? 16 : 8, hypotheses_per_second);
  return buf;
}

BenchRenderResult RunBenchRender(const BenchRenderOptions& o) {
  if (auto msg = o.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  const HandBenchmarkScene scene = MakeHandBenchmarkScene(o.tile, o.batch, o.views, o.distance_mm, o.seed, 8, o.hands);
  ThreadTeam team(o.threads);
  HypothesisEvaluator evaluator(scene.decoder, &team);
  evaluator.SetObservations(scene.tile_cameras, scene.observations);
  const auto& batches = scene.batches;
  const int kBatches = static_cast<int>(batches.size());
  std::vector<TileSums> sums(static_cast<size_t>(o.batch) * o.views);
  evaluator.ComputeSums(batches[0], sums);  // warm-up: scratch allocation, thread start

  using Clock = std::chrono::steady_clock;
  BenchRenderResult r;
  std::int64_t batches_done = 0, pixel_tests = 0, hand_pixels = 0;
  const auto start = Clock::now();
  double elapsed = 0;
  while (o.batches > 0 ? batches_done < o.batches : elapsed < o.seconds) {
    evaluator.ComputeSums(batches[batches_done % kBatches], sums);
    pixel_tests += evaluator.renderer().last_pixel_tests();
    for (const TileSums& s : sums) hand_pixels += s.rendered_skin;
    ++batches_done;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  r.hypotheses = batches_done * o.batch;
  r.hypotheses_per_second = r.hypotheses / elapsed;
  r.microseconds_per_batch = 1e6 * elapsed / batches_done;
  r.pixel_tests_per_hypothesis = double(pixel_tests) / (r.hypotheses * o.views);
  r.hand_pixels_per_tile = double(hand_pixels) / (r.hypotheses * o.views);
  return r;
}

std::vector<std::string> RunModelGallery(const std::string& out_dir) {
  std::filesystem::create_directories(out_dir);
  Camera camera;  // Kinect-like 640x480 depth camera at the origin
  const HandDecoder decoder{HandModel()};
  const auto palette = LabelPalette(decoder.Labels());
  struct NamedPose {
    const char* name;
    std::array<double, kHandParams> params;
  };
  auto pose = [](double tilt_deg, std::array<double, 20> angles_deg) {
    auto p = HandModel::OpenPalmPose({0, 0, 500});
    const Eigen::Quaterniond q(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(tilt_deg * kDeg, Eigen::Vector3d::UnitY()));
    p[3] = q.w();
    p[4] = q.x();
    p[5] = q.y();
    p[6] = q.z();
    for (int i = 0; i < 20; ++i) p[7 + i] = angles_deg[i] * kDeg;
    return p;
  };
  const NamedPose poses[] = {
      {"open_palm", pose(0, {0, 0, 10, 10, 0, 10, 10, 5, 0, 10, 10, 5, 0, 10, 10, 5, 0, 10, 10, 5})},
      {"fist", pose(20, {10, 30, 50, 60, 0, 85, 100, 70, 0, 88, 100, 70, 0, 88, 100, 70, 0, 85, 100, 70})},
      {"pointing", pose(-25, {10, 30, 40, 50, 0, 0, 5, 5, 0, 85, 100, 70, 0, 88, 100, 70, 0, 85, 100, 70})},
      {"pinch", pose(35, {20, 30, 30, 30, 5, 45, 50, 30, 0, 20, 20, 10, 0, 15, 15, 10, -5, 10, 10, 10})},
  };
  std::vector<std::string> written;
  for (const NamedPose& p : poses) {
    const RenderedImages img = RenderFull(decoder, p.params, camera);
    const std::string base = (std::filesystem::path(out_dir) / p.name).string();
    WriteDepthPng(base + "_depth.png", img.depth_mm);
    WriteLabelPng(base + "_labels.png", img.labels, palette);
    written.push_back(base + "_depth.png");
    written.push_back(base + "_labels.png");
  }
  return written;
}

void RegisterRenderCommands(CLI::App* app, CLI::App* bench) {
  auto render_opt = std::make_shared<RenderOptions>();
  CLI::App* render = app->add_subcommand("render", "Render a hand pose to a depth PNG (mm) and labels");
  render->add_option("--pose", render_opt->pose_path, "Pose JSON: {\"params\": [27 numbers], \"side\"}")->required();
  render->add_option("--camera", render_opt->camera_path, "Camera JSON: width, height, fx, fy, cx, cy")->required();
  render->add_option("--out", render_opt->depth_path, "Output 16-bit depth PNG")->required();
  render->add_option("--labels", render_opt->labels_path, "Output colour label PNG");
  render->add_option("--hand-spec", render_opt->spec_path, "Hand dimensions JSON (default: average adult)");
  render->callback([render_opt] { std::printf("%s\n", RunRender(*render_opt).c_str()); });

  auto bench_opt = std::make_shared<BenchRenderOptions>();
  CLI::App* br = bench->add_subcommand("render", "Throughput of decode + render + compare");
  br->add_option("--tile", bench_opt->tile, "Tile side in pixels (16..256)");
  br->add_option("--batch", bench_opt->batch, "Hypotheses per batch");
  br->add_option("--threads", bench_opt->threads, "Threads (0 = all cores)");
  br->add_option("--views", bench_opt->views, "Cameras per hypothesis");
  br->add_option("--seconds", bench_opt->seconds, "Measuring time");
  br->add_option("--distance-mm", bench_opt->distance_mm, "Hand distance from the camera");
  br->add_option("--seed", bench_opt->seed, "Random seed of the poses");
  br->add_option("--hands", bench_opt->hands, "1, or 2 (two-hand hypotheses, 54 parameters)");
  br->add_option("--batches", bench_opt->batches, "Run exactly this many batches (overrides --seconds)");
  br->callback([bench_opt] {
    const BenchRenderResult r = RunBenchRender(*bench_opt);
    std::printf("tile: %d\nbatch: %d\nthreads: %d\nviews: %d\n%s\n", bench_opt->tile, bench_opt->batch,
                bench_opt->threads, bench_opt->views, r.Report().c_str());
  });
}

}  // namespace mbtrack
