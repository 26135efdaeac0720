#include "mbtrack/observe/skin_detector.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

namespace mbtrack {
namespace {

// Views an Image<uint8_t> as a cv::Mat without copying.
cv::Mat View(Image<std::uint8_t>& m) { return cv::Mat(m.height(), m.width(), CV_8UC1, m.row(0)); }
cv::Mat View(const Image<std::uint8_t>& m) {
  return cv::Mat(m.height(), m.width(), CV_8UC1, const_cast<std::uint8_t*>(m.row(0)));
}

}  // namespace

std::string SkinDetectorOptions::Validate() const {
  if (!(t_max >= 0 && t_max <= 1)) return "skin t_max must be in [0, 1]";
  if (!(t_min >= 0 && t_min <= t_max)) return "skin t_min must be in [0, t_max]";
  if (min_luma < 0 || min_luma > 255) return "skin min_luma must be in [0, 255]";
  if (blobs < 1 || blobs > 16) return "skin blobs must be in [1, 16]";
  if (!(min_blob_fraction >= 0 && min_blob_fraction <= 1)) return "skin min_blob_fraction must be in [0, 1]";
  if (dilation_radius_px < 0 || dilation_radius_px > 100) return "skin dilation radius must be in [0, 100]";
  return {};
}

Image<float> SkinProbability(const SkinModel& model, const Image<Rgb8>& rgb, int min_luma) {
  Image<float> p(rgb.width(), rgb.height(), 0.0f);
  model.Probabilities(rgb.pixels(), min_luma, p.pixels());
  return p;
}

Image<std::uint8_t> HysteresisThreshold(const Image<float>& probability, double t_min, double t_max) {
  const int w = probability.width(), h = probability.height();
  Image<std::uint8_t> out(w, h, 0);
  if (out.empty()) return out;
  // Flood fill from the seeds over pixels above t_min (8-connected).
  std::vector<int> stack;
  const auto p = probability.pixels();
  const auto o = out.pixels();
  for (int i = 0; i < w * h; ++i) {
    if (p[i] > t_max && !o[i]) {
      o[i] = 1;
      stack.push_back(i);
    }
  }
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const int x = i % w, y = i / w;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const int j = ny * w + nx;
        if (!o[j] && p[j] > t_min) {
          o[j] = 1;
          stack.push_back(j);
        }
      }
    }
  }
  return out;
}

Image<std::uint8_t> KeepLargestBlob(const Image<std::uint8_t>& mask) { return KeepLargestBlobs(mask, 1); }

Image<std::uint8_t> KeepLargestBlobs(const Image<std::uint8_t>& mask, int count, double min_fraction) {
  Image<std::uint8_t> out(mask.width(), mask.height(), 0);
  if (mask.empty() || count < 1) return out;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(View(mask) != 0, labels, stats, centroids, 8, CV_32S);
  std::vector<int> order;  // labels by decreasing area; label 0 is the background
  for (int l = 1; l < n; ++l) order.push_back(l);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA);
  });
  if (order.empty()) return out;
  const double min_area = min_fraction * stats.at<int>(order[0], cv::CC_STAT_AREA);
  std::vector<std::uint8_t> keep(n, 0);
  for (int k = 0; k < std::min<int>(count, order.size()); ++k) {
    keep[order[k]] = stats.at<int>(order[k], cv::CC_STAT_AREA) >= min_area;
  }
  for (int y = 0; y < mask.height(); ++y) {
    const int* l = labels.ptr<int>(y);
    std::uint8_t* dst = out.row(y);
    for (int x = 0; x < mask.width(); ++x) dst[x] = keep[l[x]];
  }
  return out;
}

Image<std::uint8_t> SeededRegions(const Image<std::uint8_t>& levels, int count, double min_fraction) {
  Image<std::uint8_t> out(levels.width(), levels.height(), 0);
  if (levels.empty()) return out;
  // Kept per thread: a frame's labels are 4 bytes a pixel, and fresh ones each frame would be
  // fresh pages to fault in (a sequence's frames share a size, so they are reused as they are).
  thread_local cv::Mat nonzero, labels, stats, centroids;
  cv::compare(View(levels), 0, nonzero, cv::CMP_NE);
  const int n = cv::connectedComponentsWithStats(nonzero, labels, stats, centroids, 8, CV_32S);
  std::vector<std::uint8_t> seeded(n, 0);
  for (int y = 0; y < levels.height(); ++y) {
    const int* l = labels.ptr<int>(y);
    const std::uint8_t* v = levels.row(y);
    for (int x = 0; x < levels.width(); ++x) seeded[l[x]] |= v[x] >= 2;
  }
  std::vector<int> order;  // seeded labels by decreasing area (label 0 is the background)
  for (int l = 1; l < n; ++l) {
    if (seeded[l]) order.push_back(l);
  }
  std::vector<std::uint8_t> keep(n, 0);
  if (count <= 0) {
    for (int l : order) keep[l] = 1;
  } else if (!order.empty()) {
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA);
    });
    const double min_area = min_fraction * stats.at<int>(order[0], cv::CC_STAT_AREA);
    for (int k = 0; k < std::min<int>(count, order.size()); ++k) {
      keep[order[k]] = stats.at<int>(order[k], cv::CC_STAT_AREA) >= min_area;
    }
  }
  for (int y = 0; y < levels.height(); ++y) {
    const int* l = labels.ptr<int>(y);
    std::uint8_t* dst = out.row(y);
    for (int x = 0; x < levels.width(); ++x) dst[x] = keep[l[x]];
  }
  return out;
}

Image<std::uint8_t> DilateDisc(const Image<std::uint8_t>& mask, int radius_px) {
  Image<std::uint8_t> out(mask.width(), mask.height(), 0);
  if (mask.empty()) return out;
  const cv::Mat binary = View(mask) != 0;  // 0/255
  cv::Mat dilated;
  if (radius_px > 0) {
    const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius_px + 1, 2 * radius_px + 1));
    cv::dilate(binary, dilated, disc);
  } else {
    dilated = binary;
  }
  cv::Mat dst = View(out);
  cv::threshold(dilated, dst, 0, 1, cv::THRESH_BINARY);
  return out;
}

Image<std::uint8_t> DetectSkin(const SkinModel& model, const Image<Rgb8>& rgb, const SkinDetectorOptions& o) {
  if (auto msg = o.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  // The levels and one labelling stand for SkinProbability, HysteresisThreshold and
  // KeepLargestBlobs (identical masks, a third of the time: bench/skin_benchmark.cc).
  Image<std::uint8_t> levels(rgb.width(), rgb.height());
  model.Levels(rgb.pixels(), o.min_luma, o.t_min, o.t_max, levels.pixels());
  Image<std::uint8_t> mask = SeededRegions(levels, o.keep_largest_blob ? o.blobs : 0, o.min_blob_fraction);
  if (o.dilation_radius_px > 0) mask = DilateDisc(mask, o.dilation_radius_px);
  return mask;
}

double MaskAgreement::precision() const {
  const std::int64_t detected = true_positives + false_positives;
  return detected == 0 ? 1.0 : static_cast<double>(true_positives) / detected;
}

double MaskAgreement::recall() const {
  const std::int64_t present = true_positives + false_negatives;
  return present == 0 ? 1.0 : static_cast<double>(true_positives) / present;
}

MaskAgreement CompareMasks(const Image<std::uint8_t>& detected, const Image<std::uint8_t>& truth) {
  if (detected.width() != truth.width() || detected.height() != truth.height()) {
    throw std::invalid_argument("masks of different sizes");
  }
  MaskAgreement a;
  const auto d = detected.pixels();
  const auto t = truth.pixels();
  for (size_t i = 0; i < d.size(); ++i) {
    a.true_positives += d[i] && t[i];
    a.false_positives += d[i] && !t[i];
    a.false_negatives += !d[i] && t[i];
  }
  return a;
}

}  // namespace mbtrack
