#include "mbtrack/io/overlay.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <span>
#include <stdexcept>
#include <utility>

#include "mbtrack/io/file_output.h"
#include "mbtrack/render/tile.h"
#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

bool IsVideoPath(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".mp4" || ext == ".avi";
}

// Bones of the 21-keypoint skeleton: wrist to each digit's base, then along each digit.
constexpr int kBones[20][2] = {{0, 1},   {1, 2},   {2, 3},  {3, 4},   {0, 5},   {5, 6},  {6, 7},
                               {7, 8},   {0, 9},   {9, 10}, {10, 11}, {11, 12}, {0, 13}, {13, 14},
                               {14, 15}, {15, 16}, {0, 17}, {17, 18}, {18, 19}, {19, 20}};

cv::Mat Background(const OverlayFrame& f, int w, int h) {
  cv::Mat out(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
  if (f.rgb && !f.rgb->empty()) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const auto& c = (*f.rgb)(x, y);
        out.at<cv::Vec3b>(y, x) = {c[2], c[1], c[0]};
      }
  } else if (f.depth_mm && !f.depth_mm->empty()) {
    // Grey levels over the depth range actually present (near = bright).
    float lo = 1e9f, hi = 0;
    for (float z : f.depth_mm->pixels()) {
      if (z > 0) {
        lo = std::min(lo, z);
        hi = std::max(hi, z);
      }
    }
    const float range = std::max(hi - lo, 1.0f);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float z = (*f.depth_mm)(x, y);
        const auto g = static_cast<std::uint8_t>(z > 0 ? 255 - 200 * (z - lo) / range : 0);
        out.at<cv::Vec3b>(y, x) = {g, g, g};
      }
  }
  return out;
}

}  // namespace

struct OverlayWriter::Impl {
  Camera camera;
  std::vector<Rgb> palette;
  double fps = 30;
  bool video = false;
  const char* codec = "png";
  cv::VideoWriter writer;
  std::string temporary_path;  // the video until Finish()
  bool finished = false;
  int index = 0;
  std::vector<std::uint32_t> keys;
};

OverlayWriter::OverlayWriter(const std::string& path, const Camera& camera, std::vector<Rgb> palette, double fps)
    : path_(path), impl_(std::make_unique<Impl>()) {
  impl_->camera = camera;
  impl_->palette = std::move(palette);
  impl_->palette.resize(256, Rgb{0, 0, 0});
  impl_->fps = fps;
  impl_->video = IsVideoPath(path);
  const Intrinsics& k = camera.intrinsics;
  if (impl_->video) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    // H.264 first: MPEG-4 Part 2 is what many players and every browser refuse; it stays the
    // fallback for an FFmpeg without an H.264 encoder (or a size x264 rejects). The encoder
    // writes to a temporary name; Finish() renames it (io/file_output.h).
    impl_->temporary_path = TemporaryPathFor(path);
    const bool avi = std::filesystem::path(path).extension() == ".avi";
    const std::pair<int, const char*> codecs[] = {{cv::VideoWriter::fourcc('a', 'v', 'c', '1'), "h264"},
                                                  {cv::VideoWriter::fourcc('m', 'p', '4', 'v'), "mpeg4"}};
    const std::pair<int, const char*> mjpeg{cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), "mjpeg"};
    for (const auto& [fourcc, name] : avi ? std::span(&mjpeg, 1) : std::span(codecs)) {
      if (impl_->writer.open(impl_->temporary_path, fourcc, fps, cv::Size(k.width, k.height))) {
        impl_->codec = name;
        break;
      }
    }
    if (!impl_->writer.isOpened()) {
      throw std::runtime_error(path +
                               ": cannot open the video for writing (no encoder?); "
                               "give a folder instead to write PNG frames");
    }
  } else {
    std::error_code ec;
    std::filesystem::create_directories(path, ec);
    if (ec || !std::filesystem::is_directory(path)) {
      throw std::runtime_error(path + ": cannot create the overlay folder");
    }
  }
}

OverlayWriter::~OverlayWriter() {
  if (!impl_->video || impl_->finished) return;
  impl_->writer.release();
  std::error_code ec;
  std::filesystem::remove(impl_->temporary_path, ec);  // an unfinished video is not kept
}

void OverlayWriter::Finish() {
  if (!impl_->video || impl_->finished) return;
  impl_->writer.release();
  std::error_code ec;
  std::filesystem::rename(impl_->temporary_path, path_, ec);
  if (ec) throw std::runtime_error(path_ + ": cannot write the video: " + ec.message());
  impl_->finished = true;
}

const char* OverlayWriter::codec() const { return impl_->codec; }

void OverlayWriter::Write(const OverlayFrame& f) {
  const Intrinsics& k = impl_->camera.intrinsics;
  cv::Mat img = Background(f, k.width, k.height);
  if (!f.primitives.empty()) {
    impl_->keys.resize(static_cast<size_t>(k.width) * k.height);
    RenderTile(f.primitives, impl_->camera, impl_->keys);
    for (int y = 0; y < k.height; ++y) {
      for (int x = 0; x < k.width; ++x) {
        const std::uint32_t key = impl_->keys[static_cast<size_t>(y) * k.width + x];
        if (key == kBackgroundKey) continue;
        const Rgb c = impl_->palette[KeyLabel(key)];
        cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
        p = {static_cast<std::uint8_t>((p[0] + c.b) / 2), static_cast<std::uint8_t>((p[1] + c.g) / 2),
             static_cast<std::uint8_t>((p[2] + c.r) / 2)};
      }
    }
  }
  for (size_t hand = 0; hand + 21 <= f.keypoints_mm.size(); hand += 21) {  // 21 per hand
    std::array<cv::Point, 21> px;
    bool in_front = true;
    for (int i = 0; i < 21; ++i) {
      const Eigen::Vector3d& p = f.keypoints_mm[hand + i];
      in_front = in_front && p.z() > kNearPlaneMm;
      if (!in_front) break;
      const Eigen::Vector2d uv = impl_->camera.ProjectCam(p);
      px[i] = cv::Point(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
    }
    if (in_front) {
      for (const auto& b : kBones) cv::line(img, px[b[0]], px[b[1]], cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
      for (const auto& p : px) cv::circle(img, p, 2, cv::Scalar(0, 0, 255), cv::FILLED, cv::LINE_AA);
    }
  }
  if (!f.caption.empty()) {
    cv::putText(img, f.caption, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(img, f.caption, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  if (impl_->video) {
    impl_->writer.write(img);
  } else {
    char name[32];
    std::snprintf(name, sizeof name, "overlay_%06d.png", impl_->index);
    const std::string file = (std::filesystem::path(path_) / name).string();
    std::vector<std::uint8_t> png;
    if (!cv::imencode(".png", img, png)) throw std::runtime_error(file + ": cannot encode PNG");
    WritePngBytes(file, png);
  }
  ++impl_->index;
}

}  // namespace mbtrack
