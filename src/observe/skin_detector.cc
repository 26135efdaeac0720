#include "mbtrack/observe/skin_detector.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "mask_scan.h"

namespace mbtrack {
namespace {

// A row's run of nonzero pixels [x0, x1).
struct Run {
  int y, x0, x1;
};

// The 8-connected components of a mask's nonzero pixels, labelled by runs rather than pixels:
// the masks are mostly empty (a hand's box: a few hundred runs; a frame's skin: a few
// thousand), so finding the runs, eight zero bytes at a time, is most of the work, and
// OpenCV's pixel labelling took 10-14 times longer on them (bench/segmentation_benchmark.cc,
// bench/skin_benchmark.cc).
struct RunComponents {
  std::vector<Run> runs;       // row-major
  std::vector<int> component;  // per run; components numbered in row-major order of their first pixel
  std::vector<int> area;       // per component, pixels

  // Of `candidates` (components in increasing order), the `count` largest, each of at least
  // min_fraction of the largest one's area; equal areas in row-major order. Per component: kept.
  std::vector<std::uint8_t> Largest(std::vector<int> candidates, int count, double min_fraction) const {
    std::vector<std::uint8_t> keep(area.size(), 0);
    if (candidates.empty()) return keep;
    std::stable_sort(candidates.begin(), candidates.end(), [&](int a, int b) { return area[a] > area[b]; });
    const double min_area = min_fraction * area[candidates[0]];
    for (int k = 0; k < std::min<int>(count, static_cast<int>(candidates.size())); ++k) {
      keep[candidates[k]] = area[candidates[k]] >= min_area;
    }
    return keep;
  }
  // Sets the pixels of the kept components to 1 (out: zeros, the mask's size).
  void Paint(const std::vector<std::uint8_t>& keep, Image<std::uint8_t>* out) const {
    for (size_t i = 0; i < runs.size(); ++i) {
      if (keep[component[i]]) std::fill(out->row(runs[i].y) + runs[i].x0, out->row(runs[i].y) + runs[i].x1, 1);
    }
  }
};

RunComponents LabelRuns(const Image<std::uint8_t>& mask) {
  RunComponents c;
  std::vector<int> parent;  // union-find over runs; a root is its component's first run
  const auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const int w = mask.width();
  int above_begin = 0, above_end = 0;  // the previous row's runs
  for (int y = 0; y < mask.height(); ++y) {
    const std::uint8_t* row = mask.row(y);
    const int row_begin = static_cast<int>(c.runs.size());
    int above = above_begin;
    for (int x = observe_internal::NextNonzero(row, 0, w); x < w; x = observe_internal::NextNonzero(row, x, w)) {
      const int x0 = x;
      while (x < w && row[x]) ++x;
      const int me = static_cast<int>(c.runs.size());
      c.runs.push_back({y, x0, x});
      parent.push_back(me);
      // The runs above that touch pixels x0 - 1 .. x: skip those that end before x0 - 1 (the
      // last one that touches may touch this row's next run too, so it is not skipped).
      while (above < above_end && c.runs[above].x1 < x0) ++above;
      for (int a = above; a < above_end && c.runs[a].x0 <= x; ++a) {
        const int ra = find(a), rm = find(me);
        if (ra != rm) parent[std::max(ra, rm)] = std::min(ra, rm);
      }
    }
    above_begin = row_begin;
    above_end = static_cast<int>(c.runs.size());
  }
  c.component.resize(c.runs.size());
  for (size_t i = 0; i < c.runs.size(); ++i) {
    const int root = find(static_cast<int>(i));
    if (root == static_cast<int>(i)) {
      c.component[i] = static_cast<int>(c.area.size());
      c.area.push_back(0);
    } else {
      c.component[i] = c.component[root];  // root < i: already numbered
    }
    c.area[c.component[i]] += c.runs[i].x1 - c.runs[i].x0;
  }
  return c;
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
  const RunComponents c = LabelRuns(mask);
  std::vector<int> candidates(c.area.size());
  for (size_t k = 0; k < candidates.size(); ++k) candidates[k] = static_cast<int>(k);
  c.Paint(c.Largest(std::move(candidates), count, min_fraction), &out);
  return out;
}

Image<std::uint8_t> SeededRegions(const Image<std::uint8_t>& levels, int count, double min_fraction) {
  Image<std::uint8_t> out(levels.width(), levels.height(), 0);
  if (levels.empty()) return out;
  const RunComponents c = LabelRuns(levels);
  std::vector<std::uint8_t> seeded(c.area.size(), 0);
  for (size_t i = 0; i < c.runs.size(); ++i) {
    const Run& r = c.runs[i];
    const std::uint8_t* v = levels.row(r.y);
    std::uint8_t any = 0;
    for (int x = r.x0; x < r.x1; ++x) any |= v[x] >= 2;
    seeded[c.component[i]] |= any;
  }
  std::vector<int> candidates;  // the seeded components, in row-major order
  for (size_t k = 0; k < seeded.size(); ++k) {
    if (seeded[k]) candidates.push_back(static_cast<int>(k));
  }
  c.Paint(count <= 0 ? seeded : c.Largest(std::move(candidates), count, min_fraction), &out);
  return out;
}

Image<std::uint8_t> DilateDisc(const Image<std::uint8_t>& mask, int radius_px) {
  const int w = mask.width(), h = mask.height();
  Image<std::uint8_t> out(w, h, 0);
  if (mask.empty()) return out;
  const int r = std::max(radius_px, 0);
  // The disc is OpenCV's elliptic structuring element (what cv::dilate was given before, and
  // what the tests compare with): row dy of it is the run |dx| <= half[dy + r].
  std::vector<int> half(2 * r + 1, -1);
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
  for (int i = 0; i <= 2 * r; ++i) {
    for (int j = 0; j <= 2 * r; ++j) {
      if (disc.at<std::uint8_t>(i, j)) half[i] = std::max(half[i], std::abs(j - r));
    }
  }
  // Separably: each row's horizontal dilations by 0 .. r pixels (0/1 bytes), then every output
  // row the OR of the rows within r above and below, each dilated by its run's half-width.
  // Byte loops without branches, so they vectorise.
  std::vector<std::uint8_t> across(static_cast<size_t>(r + 1) * w * h);
  const auto row_of = [&](int k, int y) { return across.data() + (static_cast<size_t>(k) * h + y) * w; };
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* in = mask.row(y);
    std::uint8_t* d0 = row_of(0, y);
    for (int x = 0; x < w; ++x) d0[x] = in[x] != 0;
    for (int k = 1; k <= r; ++k) {
      const std::uint8_t* prev = row_of(k - 1, y);
      std::uint8_t* d = row_of(k, y);
      for (int x = 0; x < w; ++x) d[x] = prev[x];
      for (int x = k; x < w; ++x) d[x] |= d0[x - k];
      for (int x = 0; x + k < w; ++x) d[x] |= d0[x + k];
    }
  }
  for (int y = 0; y < h; ++y) {
    std::uint8_t* o = out.row(y);
    for (int dy = -r; dy <= r; ++dy) {
      const int k = half[dy + r], source = y + dy;
      if (k < 0 || source < 0 || source >= h) continue;
      const std::uint8_t* d = row_of(k, source);
      for (int x = 0; x < w; ++x) o[x] |= d[x];
    }
  }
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
