#include "mbtrack/observe/hand_selection.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace mbtrack {
namespace {

constexpr double kBinMm = 5.0;  // width-profile bins along the principal axis

// Union-find over pixel indices (path halving; the smaller index is the root).
int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

void Unite(std::vector<int>& parent, int a, int b) {
  a = Find(parent, a);
  b = Find(parent, b);
  if (a == b) return;
  if (a < b) {
    parent[b] = a;
  } else {
    parent[a] = b;
  }
}

// Sums over a region's pixels: count, 3D first and second moments, image-plane area (mm^2),
// pixel box.
struct Moments {
  double n = 0, area = 0;
  double s[3] = {0, 0, 0};
  double ss[6] = {0, 0, 0, 0, 0, 0};  // xx, xy, xz, yy, yz, zz
  int u0 = 1 << 30, v0 = 1 << 30, u1 = -1, v1 = -1;

  void Add(int u, int v, const Eigen::Vector3d& p, double pixel_area) {
    n += 1;
    area += pixel_area;
    for (int k = 0; k < 3; ++k) s[k] += p[k];
    ss[0] += p.x() * p.x();
    ss[1] += p.x() * p.y();
    ss[2] += p.x() * p.z();
    ss[3] += p.y() * p.y();
    ss[4] += p.y() * p.z();
    ss[5] += p.z() * p.z();
    u0 = std::min(u0, u);
    v0 = std::min(v0, v);
    u1 = std::max(u1, u);
    v1 = std::max(v1, v);
  }
  Eigen::Vector3d Mean() const { return Eigen::Vector3d(s[0], s[1], s[2]) / n; }
  Eigen::Matrix3d Covariance() const {
    const Eigen::Vector3d m = Mean();
    Eigen::Matrix3d c;
    c << ss[0] / n, ss[1] / n, ss[2] / n, ss[1] / n, ss[3] / n, ss[4] / n, ss[2] / n, ss[4] / n, ss[5] / n;
    return c - m * m.transpose();
  }
};

// 1 inside [lo, hi], falling linearly to 0 over `soft` outside.
double Soft(double x, double lo, double hi, double soft) {
  if (x < lo) return std::max(0.0, 1.0 - (lo - x) / soft);
  if (x > hi) return std::max(0.0, 1.0 - (x - hi) / soft);
  return 1.0;
}

double Percentile(std::vector<float>& v, double q) {
  if (v.empty()) return 0;
  const auto k = static_cast<size_t>(std::clamp(q, 0.0, 1.0) * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// Percentiles q[k] (ascending) of depths from a 1 mm histogram: linear time, to within 1 mm.
template <size_t N>
std::array<double, N> DepthPercentiles(const std::vector<float>& z, const std::array<double, N>& q) {
  std::array<double, N> out{};
  if (z.empty()) return out;
  const auto [lo_it, hi_it] = std::minmax_element(z.begin(), z.end());
  const double lo = std::floor(*lo_it);
  const int bins = static_cast<int>(std::min(20000.0, *hi_it - lo + 1));
  thread_local std::vector<int> hist;
  hist.assign(bins, 0);
  for (float v : z) ++hist[std::clamp(static_cast<int>(v - lo), 0, bins - 1)];
  size_t cum = 0, k = 0;
  for (int b = 0; b < bins && k < N; ++b) {
    cum += hist[b];
    while (k < N && cum > q[k] * (z.size() - 1)) out[k++] = lo + b + 0.5;
  }
  while (k < N) out[k++] = lo + bins - 0.5;
  return out;
}

// Everything one call needs: the frame, its camera and the per-pixel component labels.
struct Frame {
  const Image<float>& depth;
  const Camera& camera;
  const HandSelectionOptions& options;
  int w, h;
  int box[4];               // u0, v0, u1, v1 considered (the init box, else the image)
  std::vector<int> labels;  // component per pixel, -1 = none
  std::vector<int> sizes;   // pixels per component

  double PixelArea(float z) const { return static_cast<double>(z) * z / (camera.intrinsics.fx * camera.intrinsics.fy); }
  double Jump(float z) const { return options.depth_jump_mm * std::max(1.0, z / 750.0); }
};

// The analysis of one region (a component, or its hand part).
struct RegionPixels {
  std::vector<int> index;               // pixel indices
  std::vector<Eigen::Vector3f> points;  // their 3D points (camera frame, mm), once analysed
  double area = 0;                      // image-plane area, mm^2 (before analysis: of every pixel)
  Moments m;
  bool has_wrist = false;
  Eigen::Vector3d wrist_mm = Eigen::Vector3d::Zero();  // where the cut went (surface points' mean)
};

void Accumulate(const Frame& f, RegionPixels* r) {
  if (r->points.size() != r->index.size()) {
    r->points.resize(r->index.size());
    const Intrinsics& k = f.camera.intrinsics;
    const float ifx = static_cast<float>(1 / k.fx), ify = static_cast<float>(1 / k.fy);
    for (size_t j = 0; j < r->index.size(); ++j) {
      const int i = r->index[j];
      const float z = f.depth.pixels()[i];
      r->points[j] = {(static_cast<float>(i % f.w) - static_cast<float>(k.cx)) * ifx * z,
                      // NOLINTNEXTLINE(bugprone-integer-division): i / f.w is the pixel's row
                      (static_cast<float>(i / f.w) - static_cast<float>(k.cy)) * ify * z, z};
    }
  }
  r->m = Moments();
  for (size_t j = 0; j < r->index.size(); ++j) {
    const int i = r->index[j];
    const Eigen::Vector3d p = r->points[j].cast<double>();
    r->m.Add(i % f.w, i / f.w, p, f.PixelArea(static_cast<float>(p.z())));
  }
  r->area = r->m.area;
}

// Labels the 4-connected components of the `valid` pixels in which neighbours' depths differ by
// at most Frame::Jump (f->labels: 0..n-1, -1 elsewhere) and returns them with their pixels and
// image-plane areas (f->sizes: pixels per component).
std::vector<RegionPixels> LabelComponents(const std::vector<std::uint8_t>& valid, Frame* f) {
  const int w = f->w;
  std::vector<int>& parent = f->labels;  // union-find first, labels in the end
  parent.assign(static_cast<size_t>(w) * f->h, -1);
  for (int v = f->box[1]; v <= f->box[3]; ++v) {
    const float* row = f->depth.row(v);
    const float* up = v > f->box[1] ? f->depth.row(v - 1) : nullptr;
    for (int u = f->box[0]; u <= f->box[2]; ++u) {
      const int i = v * w + u;
      if (!valid[i]) continue;
      const float z = row[u];
      const double jump = f->Jump(z);
      // A fresh pixel joining its left neighbour takes that set's root (smaller than i).
      parent[i] = u > f->box[0] && valid[i - 1] && std::abs(row[u - 1] - z) <= jump ? Find(parent, i - 1) : i;
      if (up && valid[i - w] && std::abs(up[u] - z) <= jump) Unite(parent, i, i - w);
    }
  }
  // Parents point to smaller indices (a root is its set's smallest index), so in index order a
  // pixel's parent already holds its label when the pixel is reached: labels replace parents.
  std::vector<RegionPixels> regions;
  for (int v = f->box[1]; v <= f->box[3]; ++v) {
    for (int u = f->box[0]; u <= f->box[2]; ++u) {
      const int i = v * w + u;
      const int p = parent[i];
      if (p == -1) continue;
      int label;
      if (p == i) {
        label = static_cast<int>(regions.size());
        regions.emplace_back();
      } else {
        label = parent[p];
      }
      parent[i] = label;
      regions[label].index.push_back(i);
      regions[label].area += f->PixelArea(f->depth.pixels()[i]);
    }
  }
  f->sizes.resize(regions.size());
  for (size_t l = 0; l < regions.size(); ++l) f->sizes[l] = static_cast<int>(regions[l].index.size());
  return regions;
}

// Principal axis of a region's 3D points (unit; largest spread).
Eigen::Vector3d MajorAxis(const Moments& m) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m.Covariance());
  return eig.eigenvectors().col(2);
}

// Length of a region along `axis`: the span of 1 %-99 % of its area.
double LengthAlong(const Frame& f, const RegionPixels& r, const Eigen::Vector3d& axis, double* t_lo = nullptr,
                   double* t_hi = nullptr, std::vector<double>* t_out = nullptr) {
  const Eigen::Vector3d mean = r.m.Mean();
  std::vector<double> t(r.index.size());
  double lo = 1e300, hi = -1e300;
  for (size_t k = 0; k < r.index.size(); ++k) {
    t[k] = (r.points[k].cast<double>() - mean).dot(axis);
    lo = std::min(lo, t[k]);
    hi = std::max(hi, t[k]);
  }
  const int bins = std::clamp(static_cast<int>((hi - lo) / kBinMm) + 1, 1, 2000);
  std::vector<double> area(bins, 0.0);
  for (size_t k = 0; k < t.size(); ++k) {
    const int b = std::clamp(static_cast<int>((t[k] - lo) / kBinMm), 0, bins - 1);
    area[b] += f.PixelArea(f.depth.pixels()[r.index[k]]);
  }
  double cum = 0, a_lo = lo, a_hi = hi;
  bool found_lo = false;
  for (int b = 0; b < bins; ++b) {
    cum += area[b];
    if (!found_lo && cum >= 0.01 * r.m.area) {
      a_lo = lo + b * kBinMm;
      found_lo = true;
    }
    if (cum >= 0.99 * r.m.area) {
      a_hi = lo + (b + 1) * kBinMm;
      break;
    }
  }
  if (t_lo) *t_lo = a_lo;
  if (t_hi) *t_hi = a_hi;
  if (t_out) *t_out = std::move(t);
  return a_hi - a_lo;
}

// Cuts an arm at the wrist. The hand's end of the region is the one that does not continue
// into a surface beyond the region (a sleeve, the rest of the arm) nor leave the image, and the
// nearer one; from that end the width profile along the principal axis (the extent across it,
// so missing depth inside the hand does not narrow it) is followed to the narrowest point 80 mm
// or more from the tip: the wrist.
bool CutAtWrist(const Frame& f, int component, RegionPixels* r, double* region_length) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(r->m.Covariance());
  const Eigen::Vector3d axis = eig.eigenvectors().col(2), across = eig.eigenvectors().col(1);
  double t_lo = 0, t_hi = 0;
  std::vector<double> t;
  const double length = LengthAlong(f, *r, axis, &t_lo, &t_hi, &t);
  *region_length = length;
  const HandSelectionOptions& o = f.options;
  if (length <= o.max_hand_length_mm) return false;
  // Which end is the hand.
  constexpr double kEndMm = 40;
  double z_end[2] = {0, 0}, n_end[2] = {0, 0}, border_end[2] = {0, 0}, edge_end[2] = {0, 0}, cont_end[2] = {0, 0};
  const int w = f.w;
  for (size_t k = 0; k < t.size(); ++k) {
    const int e = t[k] < t_lo + kEndMm ? 0 : t[k] > t_hi - kEndMm ? 1 : -1;
    if (e < 0) continue;
    const int i = r->index[k];
    const int u = i % w, v = i / w;
    const float z = f.depth.pixels()[i];
    z_end[e] += z;
    n_end[e] += 1;
    border_end[e] += u <= f.box[0] + 1 || v <= f.box[1] + 1 || u >= f.box[2] - 1 || v >= f.box[3] - 1;
    // A boundary pixel continues when, within 3 px outwards, a pixel outside the region has
    // depth on the same surface.
    static constexpr int kDu[4] = {-1, 1, 0, 0}, kDv[4] = {0, 0, -1, 1};
    bool boundary = false, continues = false;
    for (int d = 0; d < 4; ++d) {
      const int un = u + kDu[d], vn = v + kDv[d];
      if (un < 0 || vn < 0 || un >= w || vn >= f.h) continue;
      if (f.labels[vn * w + un] == component) continue;
      boundary = true;
      for (int step = 1; step <= 3 && !continues; ++step) {
        const int us = u + step * kDu[d], vs = v + step * kDv[d];
        if (us < 0 || vs < 0 || us >= w || vs >= f.h) break;
        const float zs = f.depth(us, vs);
        continues = f.labels[vs * w + us] != component && zs > 0 && std::abs(zs - z) <= 2 * f.Jump(z);
      }
    }
    edge_end[e] += boundary;
    cont_end[e] += continues;
  }
  double cost[2];
  for (int e = 0; e < 2; ++e) {
    const double continuation = edge_end[e] > 0 ? cont_end[e] / edge_end[e] : 0;
    cost[e] = n_end[e] > 0
                  ? z_end[e] / n_end[e] + 300.0 * std::min(1.0, 10 * border_end[e] / n_end[e]) + 400.0 * continuation
                  : 1e300;
  }
  const int hand_end = cost[0] <= cost[1] ? 0 : 1;
  // Extent across the axis per bin of s, the distance from the hand's end.
  const double tip = hand_end == 0 ? t_lo : t_hi;
  const int bins = std::clamp(static_cast<int>(length / kBinMm) + 2, 1, 2000);
  std::vector<double> q_min(bins, 1e300), q_max(bins, -1e300);
  const Eigen::Vector3d mean = r->m.Mean();
  for (size_t k = 0; k < t.size(); ++k) {
    const double s = hand_end == 0 ? t[k] - tip : tip - t[k];
    const int b = static_cast<int>(s / kBinMm);
    if (b < 0 || b >= bins) continue;
    const double q = (r->points[k].cast<double>() - mean).dot(across);
    q_min[b] = std::min(q_min[b], q);
    q_max[b] = std::max(q_max[b], q);
  }
  std::vector<double> extent(bins, 0.0), width(bins, 0.0);
  for (int b = 0; b < bins; ++b) extent[b] = q_max[b] > q_min[b] ? q_max[b] - q_min[b] : 0.0;
  for (int b = 0; b < bins; ++b) {
    const double prev = extent[std::max(0, b - 1)], next = extent[std::min(bins - 1, b + 1)];
    width[b] = (prev + 2 * extent[b] + next) / 4;
  }
  // Closing (max then min over +-10 mm): dips shorter than ~25 mm are missing depth (a shadow
  // across the palm, a gap between curled fingers and the palm), not the wrist, which narrows
  // for good.
  {
    constexpr int kHalf = 2;
    std::vector<double> grown(bins), closed(bins);
    for (int b = 0; b < bins; ++b) {
      grown[b] = 0;
      for (int d = std::max(0, b - kHalf); d <= std::min(bins - 1, b + kHalf); ++d)
        grown[b] = std::max(grown[b], width[d]);
    }
    for (int b = 0; b < bins; ++b) {
      closed[b] = 1e300;
      for (int d = std::max(0, b - kHalf); d <= std::min(bins - 1, b + kHalf); ++d)
        closed[b] = std::min(closed[b], grown[d]);
    }
    width = std::move(closed);
  }
  // The wrist lies beyond the hand's widest part (the palm with the thumb, or spread fingers).
  int b_lo = static_cast<int>(80 / kBinMm);
  const int b_hi = std::min(static_cast<int>(o.max_hand_length_mm / kBinMm), static_cast<int>((length - 30) / kBinMm));
  {
    const int b_palm = std::min(b_hi, static_cast<int>(170 / kBinMm));
    double widest = 0;
    for (int b = 0; b <= b_palm; ++b) widest = std::max(widest, width[b]);
    for (int b = 0; b <= b_palm; ++b) {
      if (width[b] >= widest - 3.0) {
        b_lo = std::max(b_lo, b);
        break;
      }
    }
  }
  // The most distal point about as narrow as the narrowest, after which the width does not
  // grow back by more than 8 mm within 40 mm (a thumb or knuckles further down would).
  int cut = b_hi;
  if (b_hi > b_lo) {
    double w_min = 1e300;
    for (int b = b_lo; b <= b_hi; ++b) w_min = std::min(w_min, width[b]);
    int first = -1;
    for (int b = b_lo; b <= b_hi; ++b) {
      if (width[b] > w_min + 3.0) continue;
      if (first < 0) first = b;
      double rebound = 0;
      for (int d = b + 1; d <= std::min(bins - 1, b + static_cast<int>(40 / kBinMm)); ++d) {
        rebound = std::max(rebound, width[d] - width[b]);
      }
      if (rebound <= 8.0) {
        cut = b;
        break;
      }
    }
    if (cut == b_hi && first >= 0) cut = first;
  }
  const double s_cut = (cut + 0.5) * kBinMm;
  std::vector<int> kept;
  std::vector<Eigen::Vector3f> kept_points;
  kept.reserve(r->index.size());
  kept_points.reserve(r->index.size());
  Eigen::Vector3d wrist = Eigen::Vector3d::Zero();
  int wrist_n = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    const double s = hand_end == 0 ? t[k] - tip : tip - t[k];
    if (s < s_cut) {
      kept.push_back(r->index[k]);
      kept_points.push_back(r->points[k]);
    }
    if (std::abs(s - s_cut) < kBinMm) {
      wrist += r->points[k].cast<double>();
      ++wrist_n;
    }
  }
  r->has_wrist = wrist_n > 0;
  if (wrist_n > 0) r->wrist_mm = wrist / wrist_n;
  r->index = std::move(kept);
  r->points = std::move(kept_points);
  Accumulate(f, r);
  return true;
}

// Features and score of a hand part.
HandCandidate Describe(const Frame& f, const RegionPixels& r, int component, double known_length) {
  HandCandidate c;
  const Intrinsics& k = f.camera.intrinsics;
  c.pixels = static_cast<int>(r.index.size());
  c.box[0] = r.m.u0;
  c.box[1] = r.m.v0;
  c.box[2] = r.m.u1;
  c.box[3] = r.m.v1;
  c.centroid_mm = r.m.Mean();
  c.has_wrist = r.has_wrist;
  c.wrist_mm = r.wrist_mm;
  c.area_mm2 = r.m.area;
  std::vector<float> z;
  z.reserve(r.index.size());
  int border = 0;
  for (int i : r.index) {
    z.push_back(f.depth.pixels()[i]);
    const int u = i % f.w, v = i / f.w;
    border += u <= 1 || v <= 1 || u >= f.w - 2 || v >= f.h - 2;
  }
  c.border_fraction = static_cast<double>(border) / std::max<size_t>(1, r.index.size());
  const auto zq = DepthPercentiles<3>(z, {0.05, 0.5, 0.95});
  c.median_depth_mm = zq[1];
  const double z_near = zq[0], z_far = zq[2];
  c.length_mm = std::max(1.0, known_length > 0 ? known_length : LengthAlong(f, r, MajorAxis(r.m)));
  c.width_mm = c.area_mm2 / c.length_mm;
  {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(r.m.Covariance());
    c.thickness_mm = std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
  }
  const double mm_per_px = c.median_depth_mm / std::sqrt(k.fx * k.fy);

  // The part's mask in a padded box: closed (dropouts and small holes are unknown, not
  // background), its inscribed circle, contour, hull, fingers; and its surroundings.
  constexpr int kPad = 10;
  const int u0 = std::max(0, r.m.u0 - kPad), v0 = std::max(0, r.m.v0 - kPad);
  const int u1 = std::min(f.w - 1, r.m.u1 + kPad), v1 = std::min(f.h - 1, r.m.v1 + kPad);
  cv::Mat roi = cv::Mat::zeros(v1 - v0 + 1, u1 - u0 + 1, CV_8UC1);
  for (int i : r.index) roi.at<std::uint8_t>(i / f.w - v0, i % f.w - u0) = 255;
  cv::Mat closed;
  cv::morphologyEx(roi, closed, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  cv::Mat dist;
  cv::distanceTransform(closed, dist, cv::DIST_L2, cv::DIST_MASK_3);
  double r_px = 0;
  cv::Point at;
  cv::minMaxLoc(dist, nullptr, &r_px, nullptr, &at);
  c.palm_radius_mm = r_px * mm_per_px;
  {
    // The surface depth around the circle's centre (median of the part's depths within r/2).
    std::vector<float> around;
    const int pu = at.x + u0, pv = at.y + v0;
    const int rad = std::max(2, static_cast<int>(0.5 * r_px));
    for (int v = std::max(0, pv - rad); v <= std::min(f.h - 1, pv + rad); ++v) {
      for (int u = std::max(0, pu - rad); u <= std::min(f.w - 1, pu + rad); ++u) {
        if (f.labels[v * f.w + u] == component && u >= u0 && u <= u1 && v >= v0 && v <= v1 &&
            roi.at<std::uint8_t>(v - v0, u - u0)) {
          around.push_back(f.depth(u, v));
        }
      }
    }
    const double zs = around.empty() ? c.median_depth_mm : Percentile(around, 0.5);
    c.palm_mm = f.camera.Unproject(pu, pv, zs + f.options.palm_depth_offset_mm);
  }
  if (r.has_wrist) {
    // With the wrist known the palm centre is half a palm from it, towards the hand: closer than
    // the inscribed circle, which slides into closed fingers or a remnant of forearm.
    const Eigen::Vector3d dir = (c.centroid_mm - r.wrist_mm).normalized();
    c.palm_mm =
        r.wrist_mm + f.options.wrist_to_palm_mm * dir + f.options.palm_depth_offset_mm * r.wrist_mm.normalized();
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(closed, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  size_t best = 0;
  for (size_t i = 1; i < contours.size(); ++i) {
    if (contours[i].size() > contours[best].size()) best = i;
  }
  if (!contours.empty() && contours[best].size() >= 5) {
    std::vector<int> hull;
    cv::convexHull(contours[best], hull, false, false);
    std::vector<cv::Point> hull_points;
    for (int i : hull) hull_points.push_back(contours[best][i]);
    const double hull_area = cv::contourArea(hull_points);
    c.solidity = hull_area > 0 ? cv::countNonZero(closed) / hull_area : 0;
    if (hull.size() >= 3) {
      std::sort(hull.begin(), hull.end());
      std::vector<cv::Vec4i> defects;
      try {
        cv::convexityDefects(contours[best], hull, defects);
      } catch (const cv::Exception&) {
        defects.clear();  // self-intersecting hulls of odd shapes: no fingers counted
      }
      const double gap_px = 18.0 / mm_per_px;
      for (const cv::Vec4i& d : defects) c.fingers += d[3] / 256.0 > gap_px;
      c.fingers = std::min(c.fingers, 5);
    }
  }
  // Surroundings: pixels with depth within ~8 px outside the part, not of the same region.
  cv::Mat grown;
  cv::dilate(closed, grown, cv::getStructuringElement(cv::MORPH_RECT, {17, 17}));
  // Missing depth there, and specks too small to be a surface (sensor noise along silhouettes),
  // are unknown: they count 0.6 towards "behind" (out of range, or lost at the silhouette).
  int ring = 0, unknown = 0, behind = 0, occluders = 0;
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      if (!grown.at<std::uint8_t>(v - v0, u - u0) || closed.at<std::uint8_t>(v - v0, u - u0)) continue;
      const int l = f.labels[v * f.w + u];
      if (l == component) continue;
      ++ring;
      const float zr = f.depth(u, v);
      if (!(zr > 0) || (l >= 0 && f.sizes[l] < f.options.min_pixels)) {
        ++unknown;
        continue;
      }
      behind += zr > z_far + 50;
      occluders += zr < z_near - 30;
    }
  }
  c.behind_fraction = ring > 0 ? (behind + 0.6 * unknown) / ring : 0.6;
  c.occluder_fraction = ring > 0 ? static_cast<double>(occluders) / ring : 0.0;

  // The score: a product of soft memberships (docs/hand_selection.md).
  const double size = Soft(c.length_mm, 70, 230, 40) * Soft(c.area_mm2, 3500, 19000, 5000) *
                      Soft(c.width_mm, 30, 105, 20) * Soft(c.palm_radius_mm, 12, 48, 8);
  // A hand held up has the body or the room behind it and nothing in front of it; a face or a
  // neck has the hand, the chin or hair in front of parts of it.
  const double front = Soft(c.behind_fraction, 0.55, 1.0, 0.25) * Soft(c.occluder_fraction, 0.0, 0.1, 0.25);
  const double fingers = 0.75 + 0.125 * std::min(c.fingers, 2);
  const double inside = 1.0 - 0.5 * std::min(1.0, 20 * c.border_fraction);
  c.score = size * front * fingers * inside;
  return c;
}

}  // namespace

std::string HandSelectionOptions::Validate() const {
  if (init_box && !((*init_box)[2] > 0 && (*init_box)[3] > 0 && std::isfinite((*init_box)[0]) &&
                    std::isfinite((*init_box)[1]) && std::isfinite((*init_box)[2]) && std::isfinite((*init_box)[3]))) {
    return "--init-box needs a positive width and height (x,y,w,h in pixels)";
  }
  if (!(depth_jump_mm > 0 && depth_jump_mm <= 500)) return "depth jump must be in (0, 500] mm";
  if (min_pixels < 1) return "min_pixels must be >= 1";
  if (!(near_band_mm > 0)) return "near band must be positive";
  if (!(depth_only_max_behind_mm > 0)) return "depth-only range behind the nearest surface must be positive";
  if (!(max_hand_length_mm >= 100 && max_hand_length_mm <= 500)) return "max hand length must be in [100, 500] mm";
  if (!(palm_depth_offset_mm >= 0 && palm_depth_offset_mm <= 50)) return "palm depth offset must be in [0, 50] mm";
  if (!(wrist_to_palm_mm >= 0 && wrist_to_palm_mm <= 150)) return "wrist to palm distance must be in [0, 150] mm";
  if (!(min_score >= 0 && min_score <= 1)) return "min_score must be in [0, 1]";
  if (max_candidates < 1 || max_candidates > 64) return "max_candidates must be in [1, 64]";
  return {};
}

std::string HandCandidate::Describe() const {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "score %.3f cut %d pixels %d z %.0f len %.0f width %.0f area %.0f palm_r %.0f thick %.1f solid %.2f "
                "fingers %d behind %.2f occluded %.2f border %.3f region_len %.0f",
                score, forearm_cut ? 1 : 0, pixels, median_depth_mm, length_mm, width_mm, area_mm2, palm_radius_mm,
                thickness_mm, solidity, fingers, behind_fraction, occluder_fraction, border_fraction, region_length_mm);
  return buf;
}

std::vector<HandCandidate> SelectHandCandidates(const Image<float>& depth_mm, const Image<std::uint8_t>* skin,
                                                const Camera& camera, const HandSelectionOptions& options) {
  if (auto msg = options.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  const int w = depth_mm.width(), h = depth_mm.height();
  if (w != camera.intrinsics.width || h != camera.intrinsics.height) {
    throw std::invalid_argument("depth image is " + std::to_string(w) + "x" + std::to_string(h) +
                                " but the camera is " + std::to_string(camera.intrinsics.width) + "x" +
                                std::to_string(camera.intrinsics.height));
  }
  if (skin && (skin->width() != w || skin->height() != h)) {
    throw std::invalid_argument("skin mask and depth image differ in size");
  }
  std::vector<HandCandidate> out;
  if (w == 0 || h == 0) return out;
  Frame f{depth_mm, camera, options, w, h, {0, 0, w - 1, h - 1}, {}, {}};
  if (options.init_box) {
    const auto& b = *options.init_box;
    f.box[0] = std::clamp(static_cast<int>(std::floor(b[0])), 0, w - 1);
    f.box[1] = std::clamp(static_cast<int>(std::floor(b[1])), 0, h - 1);
    f.box[2] = std::clamp(static_cast<int>(std::ceil(b[0] + b[2])) - 1, 0, w - 1);
    f.box[3] = std::clamp(static_cast<int>(std::ceil(b[1] + b[3])) - 1, 0, h - 1);
  }
  std::vector<std::uint8_t> valid(static_cast<size_t>(w) * h, 0);
  int any = 0;
  for (int v = f.box[1]; v <= f.box[3]; ++v) {
    for (int u = f.box[0]; u <= f.box[2]; ++u) {
      const int i = v * w + u;
      const float z = depth_mm.pixels()[i];
      valid[i] = std::isfinite(z) && z > 0 && (!skin || skin->pixels()[i]);
      any += valid[i];
    }
  }
  if (any == 0) return out;
  if (!skin) {
    // Depth alone: the hand is held towards the camera; surfaces far behind the nearest one (the
    // room) are not searched.
    std::vector<float> z;
    z.reserve(any);
    for (size_t i = 0; i < valid.size(); ++i) {
      if (valid[i]) z.push_back(depth_mm.pixels()[i]);
    }
    const double limit = DepthPercentiles<1>(z, {0.002})[0] + options.depth_only_max_behind_mm;
    for (size_t i = 0; i < valid.size(); ++i) valid[i] = valid[i] && depth_mm.pixels()[i] <= limit;
  }

  // Components' pixel lists and moments.
  std::vector<RegionPixels> regions = LabelComponents(valid, &f);

  // Components far larger than a hand with its forearm (a body in depth alone, a skin-coloured
  // wall): keep their near layer (the hand held in front), then split again.
  // The band narrows in rounds (x 0.6) while a component stays huge: a hand beside the face is
  // as near as the face, and joined to it through the arm, shoulders and neck.
  constexpr double kHugeMm2 = 50000;
  double band = options.near_band_mm;
  for (int round = 0; round < 3; ++round, band *= 0.6) {
    bool reduced = false;
    for (RegionPixels& r : regions) {
      if (static_cast<int>(r.index.size()) < options.min_pixels || r.area <= kHugeMm2) continue;
      std::vector<float> z;
      z.reserve(r.index.size());
      for (int i : r.index) z.push_back(depth_mm.pixels()[i]);
      const double near = DepthPercentiles<1>(z, {0.005})[0];
      for (int i : r.index) valid[i] = depth_mm.pixels()[i] <= near + band;
      reduced = true;
    }
    if (!reduced) break;
    regions = LabelComponents(valid, &f);
  }

  // Analyse the plausible components, largest area first.
  std::vector<int> order;
  for (int l = 0; l < static_cast<int>(regions.size()); ++l) {
    const RegionPixels& r = regions[l];
    if (static_cast<int>(r.index.size()) >= options.min_pixels && r.area >= 1500 && r.area <= kHugeMm2) {
      order.push_back(l);
    }
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) { return regions[a].area > regions[b].area; });
  if (static_cast<int>(order.size()) > options.max_candidates) order.resize(options.max_candidates);
  for (int l : order) {
    RegionPixels& r = regions[l];
    Accumulate(f, &r);
    const int region_pixels = static_cast<int>(r.index.size());
    double region_length = 0;
    const bool cut = CutAtWrist(f, l, &r, &region_length);
    if (static_cast<int>(r.index.size()) < options.min_pixels) continue;
    HandCandidate c = Describe(f, r, l, cut ? 0.0 : region_length);
    c.forearm_cut = cut;
    c.region_pixels = region_pixels;
    c.region_length_mm = region_length;
    if (c.score < options.min_score && !options.keep_rejected) continue;
    c.mask = Image<std::uint8_t>(w, h, 0);
    for (int i : r.index) c.mask.pixels()[i] = 1;
    out.push_back(std::move(c));
  }
  std::sort(out.begin(), out.end(), [&](const HandCandidate& a, const HandCandidate& b) {
    if (options.mode == HandSelectionMode::kNearest) {
      const bool aa = a.score >= options.min_score, ba = b.score >= options.min_score;
      if (aa != ba) return aa;
      if (aa && a.median_depth_mm != b.median_depth_mm) return a.median_depth_mm < b.median_depth_mm;
    }
    return a.score > b.score;
  });
  return out;
}

}  // namespace mbtrack
