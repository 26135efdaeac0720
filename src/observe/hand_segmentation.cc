#include "mbtrack/observe/hand_segmentation.h"

#include "mbtrack/observe/skin_detector.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace mbtrack {
namespace {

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
  if (max_regions < 1 || max_regions > 16) return "max_regions must be in [1, 16]";
  return {};
}

HandSegmentation SegmentHand(const Image<float>& depth_mm, const Image<std::uint8_t>* skin,
                             const Camera& camera, std::span<const Eigen::Vector3d> previous_palms_mm,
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
  std::vector<double> references;  // depths the gate is centred on
  for (const Eigen::Vector3d& p : previous_palms_mm) references.push_back(p.z());
  const bool previous = !previous_palms_mm.empty();
  const auto keep_largest = [&] {
    seg.mask = KeepLargestBlobs(seg.mask, options.max_regions, 0.05);
  };
  if (skin) {
    std::vector<float> skin_depths;
    for (int i = 0; i < w * h; ++i) {
      seg.mask.pixels()[i] = skin->pixels()[i] != 0;
      if (!previous && seg.mask.pixels()[i] && valid(depth_mm.pixels()[i])) {
        skin_depths.push_back(depth_mm.pixels()[i]);
      }
    }
    if (!previous) references.push_back(Median(skin_depths));
  } else if (previous) {
    const double r2 = options.radius_mm * options.radius_mm;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const float z = depth_mm(x, y);
        if (!valid(z)) continue;
        const Eigen::Vector3d point = camera.Unproject(x, y, z);
        for (const Eigen::Vector3d& p : previous_palms_mm) {
          if ((point - p).squaredNorm() <= r2) {
            seg.mask(x, y) = 1;
            break;
          }
        }
      }
    }
    keep_largest();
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
    keep_largest();
    std::vector<float> d;
    for (int i = 0; i < w * h; ++i) {
      if (seg.mask.pixels()[i]) d.push_back(depth_mm.pixels()[i]);
    }
    references.push_back(Median(d));
  }
  const auto near_a_reference = [&](float z) {
    for (double r : references) {
      if (std::abs(z - r) <= options.depth_window_mm) return true;
    }
    return false;
  };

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
      if (valid(z) && !near_a_reference(z)) {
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

std::vector<MaskRegion> LargestRegions(const HandSegmentation& seg, const Camera& camera, int count) {
  std::vector<MaskRegion> regions;
  if (seg.mask.empty() || count < 1) return regions;
  const int w = seg.mask.width(), h = seg.mask.height();
  cv::Mat m(h, w, CV_8UC1, const_cast<std::uint8_t*>(seg.mask.row(0)));
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(m != 0, labels, stats, centroids, 8, CV_32S);
  std::vector<MaskRegion> all(std::max(n - 1, 0));
  for (MaskRegion& r : all) {
    r.box[0] = w;
    r.box[1] = h;
    r.box[2] = r.box[3] = -1;
  }
  for (int y = 0; y < h; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < w; ++x) {
      if (l[x] == 0) continue;
      MaskRegion& r = all[l[x] - 1];
      ++r.pixels;
      r.box[0] = std::min<double>(r.box[0], x);
      r.box[1] = std::min<double>(r.box[1], y);
      r.box[2] = std::max<double>(r.box[2], x);
      r.box[3] = std::max<double>(r.box[3], y);
      const float z = seg.depth_mm(x, y);
      if (z > 0) {
        r.centroid_mm += camera.Unproject(x, y, z);
        ++r.with_depth;
      }
    }
  }
  for (MaskRegion& r : all) {
    if (r.with_depth > 0) r.centroid_mm /= r.with_depth;
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const MaskRegion& a, const MaskRegion& b) { return a.pixels > b.pixels; });
  if (static_cast<int>(all.size()) > count) all.resize(count);
  return all;
}

}  // namespace mbtrack
