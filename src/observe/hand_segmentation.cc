#include "mbtrack/observe/hand_segmentation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <utility>
#include <vector>

#include "mask_scan.h"
#include "mbtrack/observe/skin_detector.h"

namespace mbtrack {
namespace {

double Median(std::vector<float> v) {
  if (v.empty()) return 0;
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Calls f(x) for each x in [x0, x1) where row[x] != 0, in increasing x.
template <typename F>
inline void ForEachNonzero(const std::uint8_t* row, int x0, int x1, F&& f) {
  for (int x = observe_internal::NextNonzero(row, x0, x1); x < x1; x = observe_internal::NextNonzero(row, x + 1, x1)) {
    f(x);
  }
}

// Camera::Unproject with the per-column factor (u - cx) / fx tabulated: the same operations in
// the same order, so the same points, without two divisions per pixel.
class Unprojector {
 public:
  Unprojector(const Camera& camera, int x0, int x1) : x0_(x0), camera_(camera), column_(std::max(x1 - x0, 0)) {
    for (int x = x0; x < x1; ++x) column_[x - x0] = (x - camera.intrinsics.cx) / camera.intrinsics.fx;
  }
  void SetRow(int y) { row_ = (y - camera_.intrinsics.cy) / camera_.intrinsics.fy; }
  Eigen::Vector3d operator()(int x, double z) const { return {column_[x - x0_] * z, row_ * z, z}; }

 private:
  int x0_;
  const Camera& camera_;
  std::vector<double> column_;
  double row_ = 0;
};

// The mask dilated by `radius_px`, its own pixels marked seen and the added ones rim.
Image<std::uint8_t> DilateMarkingRim(const Image<std::uint8_t>& mask, int radius_px) {
  Image<std::uint8_t> out = radius_px > 0 ? DilateDisc(mask, radius_px) : mask;
  const auto m = mask.pixels();
  const auto o = out.pixels();
  for (size_t i = 0; i < o.size(); ++i) o[i] = m[i] ? kHandMaskSeen : o[i] ? kHandMaskRim : 0;
  return out;
}

}  // namespace

std::string HandSegmentationOptions::Validate() const {
  if (!(depth_window_mm > 0) || !(radius_mm > 0)) {
    return "segmentation windows must be positive";
  }
  if (min_pixels < 1) return "min_pixels must be >= 1";
  if (max_regions < 1 || max_regions > 16) return "max_regions must be in [1, 16]";
  if (dilation_radius_px < 0 || dilation_radius_px > 50) return "dilation_radius_px must be in [0, 50]";
  if (!(forearm_margin_mm >= 0)) return "forearm_margin_mm must be >= 0";
  if (auto msg = selection.Validate(); !msg.empty()) return msg;
  return {};
}

HandSegmentation SegmentHand(const Image<float>& depth_mm, const Image<std::uint8_t>* skin, const Camera& camera,
                             std::span<const Eigen::Vector3d> previous_palms_mm, const HandSegmentationOptions& options,
                             std::span<const WristPlane> previous_wrists) {
  HandSegmentation seg;
  SegmentHand(depth_mm, skin, camera, previous_palms_mm, options, previous_wrists, &seg);
  return seg;
}

void SegmentHand(const Image<float>& depth_mm, const Image<std::uint8_t>* skin, const Camera& camera,
                 std::span<const Eigen::Vector3d> previous_palms_mm, const HandSegmentationOptions& options,
                 std::span<const WristPlane> previous_wrists, HandSegmentation* out) {
  if (!previous_wrists.empty() && previous_wrists.size() != previous_palms_mm.size()) {
    throw std::invalid_argument("SegmentHand: one wrist plane per previous palm");
  }
  const int w = depth_mm.width(), h = depth_mm.height();
  if (w != camera.intrinsics.width || h != camera.intrinsics.height) {
    throw std::invalid_argument("depth image is " + std::to_string(w) + "x" + std::to_string(h) +
                                " but the camera is " + std::to_string(camera.intrinsics.width) + "x" +
                                std::to_string(camera.intrinsics.height));
  }
  if (skin && (skin->width() != w || skin->height() != h)) {
    throw std::invalid_argument("skin mask and depth image differ in size");
  }
  // A fresh segmentation in the images of *out when they have the frame's size.
  HandSegmentation& seg = *out;
  {
    HandSegmentation fresh;
    fresh.mask = std::move(seg.mask);
    fresh.depth_mm = std::move(seg.depth_mm);
    seg = std::move(fresh);
  }
  if (seg.mask.width() == w && seg.mask.height() == h && seg.depth_mm.width() == w && seg.depth_mm.height() == h) {
    std::fill(seg.mask.pixels().begin(), seg.mask.pixels().end(), 0);
    std::fill(seg.depth_mm.pixels().begin(), seg.depth_mm.pixels().end(), 0.0f);
  } else {
    seg.mask = Image<std::uint8_t>(w, h, 0);
    seg.depth_mm = Image<float>(w, h, 0.0f);
  }
  // Finite and positive; written with comparisons only, so the frame-wide count vectorises.
  auto valid = [](float z) { return (z > 0.0f) & (z < std::numeric_limits<float>::infinity()); };
  for (float z : depth_mm.pixels()) seg.valid_depth_pixels += valid(z);
  if (seg.valid_depth_pixels == 0) return;
  // Where seg.mask may be non-zero, for the gate below: the whole frame, or the kept pixels' box.
  int gate_x0 = 0, gate_y0 = 0, gate_x1 = w, gate_y1 = h;

  // Candidate pixels and the reference depth of the gate.
  std::vector<double> references;  // depths the gate is centred on
  for (const Eigen::Vector3d& p : previous_palms_mm) references.push_back(p.z());
  const int dilation = skin ? options.dilation_radius_px : 0;
  if (!previous_palms_mm.empty()) {
    // Near the previous palms: a hand moves a few centimetres per frame, a face or a torso
    // behind it, or an arm beyond the wrist, mostly stays outside the radius. Only the window
    // where the spheres around the palms project (grown by the dilation) can hold such pixels.
    int x0 = w, y0 = h, x1 = 0, y1 = 0;
    for (const Eigen::Vector3d& p : previous_palms_mm) {
      if (p.z() <= options.radius_mm) {
        x0 = y0 = 0;
        x1 = w;
        y1 = h;
        break;
      }
      const Eigen::Vector2d uv = camera.ProjectCam(p);
      const double r =
          std::max(camera.intrinsics.fx, camera.intrinsics.fy) * options.radius_mm / (p.z() - options.radius_mm);
      x0 = std::min(x0, static_cast<int>(std::floor(uv.x() - r)) - dilation);
      y0 = std::min(y0, static_cast<int>(std::floor(uv.y() - r)) - dilation);
      x1 = std::max(x1, static_cast<int>(std::ceil(uv.x() + r)) + dilation + 1);
      y1 = std::max(y1, static_cast<int>(std::ceil(uv.y() + r)) + dilation + 1);
    }
    x0 = std::clamp(x0, 0, w);
    y0 = std::clamp(y0, 0, h);
    x1 = std::clamp(x1, x0, w);
    y1 = std::clamp(y1, y0, h);
    // Mark the kept pixels in seg.mask and their box; the blobs and the dilation then run on
    // that box only (grown by the dilation), not the whole frame.
    int bx0 = w, by0 = h, bx1 = -1, by1 = -1;
    const auto keep = [&](int x, int y) {
      seg.mask(x, y) = 1;
      bx0 = std::min(bx0, x);
      by0 = std::min(by0, y);
      bx1 = std::max(bx1, x);
      by1 = std::max(by1, y);
    };
    const double r2 = options.radius_mm * options.radius_mm;
    Unprojector unproject(camera, x0, x1);
    const auto candidate = [&](int x, int y) {
      const float z = depth_mm(x, y);
      if (!valid(z)) {
        // A skin pixel without depth stays a candidate: missing depth is unknown.
        if (skin) keep(x, y);
        return;
      }
      const Eigen::Vector3d point = unproject(x, z);
      for (size_t k = 0; k < previous_palms_mm.size(); ++k) {
        if ((point - previous_palms_mm[k]).squaredNorm() > r2) continue;
        if (!previous_wrists.empty()) {
          const WristPlane& wp = previous_wrists[k];
          if ((point - wp.wrist_mm).dot(wp.into_hand) < -options.forearm_margin_mm) continue;  // forearm
        }
        keep(x, y);
        break;
      }
    };
    for (int y = y0; y < y1; ++y) {
      unproject.SetRow(y);
      if (skin) {  // only skin pixels are candidates
        ForEachNonzero(skin->row(y), x0, x1, [&](int x) { candidate(x, y); });
      } else {
        for (int x = x0; x < x1; ++x) {
          if (valid(depth_mm(x, y))) candidate(x, y);
        }
      }
    }
    gate_x1 = gate_y1 = 0;  // nothing kept: nothing to gate
    if (bx1 >= 0) {
      bx0 = std::max(bx0 - dilation, 0);
      by0 = std::max(by0 - dilation, 0);
      bx1 = std::min(bx1 + dilation + 1, w);
      by1 = std::min(by1 + dilation + 1, h);
      Image<std::uint8_t> box(bx1 - bx0, by1 - by0);
      for (int y = by0; y < by1; ++y) std::copy_n(seg.mask.row(y) + bx0, bx1 - bx0, box.row(y - by0));
      box = KeepLargestBlobs(box, options.max_regions, 0.05);
      box = DilateMarkingRim(box, dilation);
      for (int y = by0; y < by1; ++y) std::copy_n(box.row(y - by0), bx1 - bx0, seg.mask.row(y) + bx0);
      gate_x0 = bx0;
      gate_y0 = by0;
      gate_x1 = bx1;
      gate_y1 = by1;
    }
  } else {
    // No previous position: choose the hand(s) by what a hand is, not by area.
    const std::vector<HandCandidate> candidates = SelectHandCandidates(depth_mm, skin, camera, options.selection);
    std::vector<float> d;
    for (size_t c = 0; c < candidates.size() && static_cast<int>(c) < options.max_regions; ++c) {
      const auto m = candidates[c].mask.pixels();
      for (size_t i = 0; i < m.size(); ++i) {
        if (!m[i]) continue;
        seg.mask.pixels()[i] = 1;
        if (valid(depth_mm.pixels()[i])) d.push_back(depth_mm.pixels()[i]);
      }
    }
    if (d.empty()) return;  // nothing hand-like in view
    references.push_back(Median(d));
    // The skin mask's conservative extent (the paper's dilation); a depth region has exact edges.
    seg.mask = DilateMarkingRim(seg.mask, dilation);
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
  Unprojector unproject(camera, gate_x0, gate_x1);
  for (int y = gate_y0; y < gate_y1; ++y) {
    unproject.SetRow(y);
    ForEachNonzero(seg.mask.row(y), gate_x0, gate_x1, [&](int x) {
      const float z = depth_mm(x, y);
      if (valid(z) && !near_a_reference(z)) {
        seg.mask(x, y) = 0;  // skin-coloured, but far from the hand: not the hand
        return;
      }
      ++seg.pixels;
      seg.box[0] = std::min<double>(seg.box[0], x);
      seg.box[1] = std::min<double>(seg.box[1], y);
      seg.box[2] = std::max<double>(seg.box[2], x);
      seg.box[3] = std::max<double>(seg.box[3], y);
      if (valid(z)) {
        seg.depth_mm(x, y) = z;
        hand_depths.push_back(z);
        sum += unproject(x, z);
        ++with_depth;
      }
    });
  }
  if (with_depth > 0) seg.centroid_mm = sum / with_depth;
  seg.median_depth_mm = Median(hand_depths);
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
