#include "mbtrack/observe/hand_segmentation.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace mbtrack {
namespace {

// Keeps only the largest 8-connected region of a 0/1 mask.
void KeepLargestRegion(Image<std::uint8_t>* mask) {
  cv::Mat m(mask->height(), mask->width(), CV_8UC1, mask->pixels().data());
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
  if (n <= 2) return;  // background only, or one region
  int best = 1;
  for (int l = 2; l < n; ++l) {
    if (stats.at<int>(l, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = l;
  }
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) (*mask)(x, y) = labels.at<int>(y, x) == best;
  }
}

double Median(std::vector<float> v) {
  if (v.empty()) return 0;
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::string HandSegmentationOptions::Validate() const {
  if (!(depth_window_mm > 0) || !(radius_mm > 0) || !(near_band_mm > 0)) {
    return "segmentation windows must be positive";
  }
  if (min_pixels < 1) return "min_pixels must be >= 1";
  return {};
}

HandSegmentation SegmentHand(const Image<float>& depth_mm, const Image<std::uint8_t>* skin,
                             const Camera& camera,
                             const std::optional<Eigen::Vector3d>& previous_palm_mm,
                             const HandSegmentationOptions& options) {
  const int w = depth_mm.width(), h = depth_mm.height();
  if (w != camera.intrinsics.width || h != camera.intrinsics.height) {
    throw std::invalid_argument("depth image is " + std::to_string(w) + "x" + std::to_string(h) +
                                " but the camera is " + std::to_string(camera.intrinsics.width) +
                                "x" + std::to_string(camera.intrinsics.height));
  }
  if (skin && (skin->width() != w || skin->height() != h)) {
    throw std::invalid_argument("skin mask and depth image differ in size");
  }
  HandSegmentation seg;
  seg.mask = Image<std::uint8_t>(w, h, 0);
  seg.depth_mm = Image<float>(w, h, 0.0f);
  auto valid = [](float z) { return std::isfinite(z) && z > 0; };
  for (float z : depth_mm.pixels()) seg.valid_depth_pixels += valid(z);
  if (seg.valid_depth_pixels == 0) return seg;

  // Candidate pixels and the reference depth of the gate. (Depth lists are built only where a
  // median or percentile needs them: appending every pixel's depth costs more than the rest.)
  double reference = 0;
  if (skin) {
    std::vector<float> skin_depths;
    for (int i = 0; i < w * h; ++i) {
      seg.mask.pixels()[i] = skin->pixels()[i] != 0;
      if (!previous_palm_mm && seg.mask.pixels()[i] && valid(depth_mm.pixels()[i])) {
        skin_depths.push_back(depth_mm.pixels()[i]);
      }
    }
    reference = previous_palm_mm ? previous_palm_mm->z() : Median(skin_depths);
  } else if (previous_palm_mm) {
    reference = previous_palm_mm->z();
    const double r2 = options.radius_mm * options.radius_mm;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const float z = depth_mm(x, y);
        seg.mask(x, y) = valid(z) && (camera.Unproject(x, y, z) - *previous_palm_mm).squaredNorm() <= r2;
      }
    }
    KeepLargestRegion(&seg.mask);
  } else {
    // First frame without colour: the hand is the largest region near the nearest surface
    // (the 1st percentile of depth, robust to a few flying pixels).
    std::vector<float> all_depths;
    all_depths.reserve(seg.valid_depth_pixels);
    for (float z : depth_mm.pixels()) {
      if (valid(z)) all_depths.push_back(z);
    }
    auto p1 = all_depths.begin() + all_depths.size() / 100;
    std::nth_element(all_depths.begin(), p1, all_depths.end());
    const double nearest = *p1;
    for (int i = 0; i < w * h; ++i) {
      const float z = depth_mm.pixels()[i];
      seg.mask.pixels()[i] = valid(z) && z <= nearest + options.near_band_mm;
    }
    KeepLargestRegion(&seg.mask);
    std::vector<float> d;
    for (int i = 0; i < w * h; ++i) {
      if (seg.mask.pixels()[i]) d.push_back(depth_mm.pixels()[i]);
    }
    reference = Median(d);
  }

  // Gate depth; a hand pixel without depth stays in o_s (the skin map) with o_d = 0.
  std::vector<float> hand_depths;
  hand_depths.reserve(static_cast<size_t>(w) * h / 8);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int with_depth = 0;
  seg.box[0] = w;
  seg.box[1] = h;
  seg.box[2] = seg.box[3] = -1;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!seg.mask(x, y)) continue;
      const float z = depth_mm(x, y);
      if (valid(z) && std::abs(z - reference) > options.depth_window_mm) {
        seg.mask(x, y) = 0;  // skin-coloured, but far from the hand: not the hand
        continue;
      }
      ++seg.pixels;
      seg.box[0] = std::min<double>(seg.box[0], x);
      seg.box[1] = std::min<double>(seg.box[1], y);
      seg.box[2] = std::max<double>(seg.box[2], x);
      seg.box[3] = std::max<double>(seg.box[3], y);
      if (valid(z)) {
        seg.depth_mm(x, y) = z;
        hand_depths.push_back(z);
        sum += camera.Unproject(x, y, z);
        ++with_depth;
      }
    }
  }
  if (with_depth > 0) seg.centroid_mm = sum / with_depth;
  seg.median_depth_mm = Median(hand_depths);
  return seg;
}

}  // namespace mbtrack
