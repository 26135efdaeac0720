#include "mbtrack/objective/fit_quality.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mbtrack {

std::string FitVerdictOptions::Validate() const {
  if (!(max_objective_jump == 0 || max_objective_jump > 1)) return "max_objective_jump must be 0 (off) or > 1";
  if (!(min_explained >= 0 && min_explained <= 1)) return "min_explained must be in [0, 1]";
  if (!(max_unexplained_core >= 0 && max_unexplained_core <= 1)) return "max_unexplained_core must be in [0, 1]";
  if (!(min_precision >= 0 && min_precision <= 1)) return "min_precision must be in [0, 1]";
  if (min_visible_pixels < 0) return "min_visible_pixels must be >= 0";
  if (!(max_unexplained_skin >= 0 && max_unexplained_skin <= 1)) return "max_unexplained_skin must be in [0, 1]";
  return {};
}

FitQuality MeasureFit(const RenderedImages& rendered, const Image<float>& depth_mm, const Image<std::uint8_t>& skin,
                      std::span<const std::uint8_t, 256> label_part, int parts, double clamp_mm) {
  const int w = rendered.labels.width(), h = rendered.labels.height();
  if (rendered.depth_mm.width() != w || rendered.depth_mm.height() != h || depth_mm.width() != w ||
      depth_mm.height() != h || skin.width() != w || skin.height() != h) {
    throw std::invalid_argument("MeasureFit: the rendering and the observation differ in size");
  }
  FitQuality q;
  q.parts.resize(parts);
  double residual = 0;
  const auto labels = rendered.labels.pixels();
  const auto rd = rendered.depth_mm.pixels();
  const auto od = depth_mm.pixels();
  const auto os = skin.pixels();
  for (size_t i = 0; i < labels.size(); ++i) {
    const bool observed = os[i] != 0;
    const bool has_depth = od[i] > 0;
    const int part = label_part[labels[i]] - 1;
    q.observed_skin += observed;
    q.observed_pixels += observed && has_depth;
    if (part < 0 || part >= parts) {
      q.unexplained_skin += observed;
      continue;
    }
    const double diff = has_depth ? std::abs(od[i] - rd[i]) : 0.0;
    const bool agrees = diff < clamp_mm;
    ++q.parts[part].visible_pixels;
    q.parts[part].matched_pixels += observed && agrees;
    if (observed && has_depth && agrees) {
      ++q.explained_pixels;
      residual += diff;
    }
  }
  q.depth_residual_mm = q.explained_pixels > 0 ? residual / q.explained_pixels : 0.0;
  // The unexplained observed pixels with depth, eroded by 3 x 3 (the border counts as explained).
  std::vector<std::uint8_t> missed(labels.size(), 0);
  for (size_t i = 0; i < labels.size(); ++i) {
    if (os[i] == 0 || !(od[i] > 0)) continue;
    const int part = label_part[labels[i]] - 1;
    missed[i] = part < 0 || part >= parts || !(std::abs(od[i] - rd[i]) < clamp_mm);
  }
  for (int y = 1; y + 1 < h; ++y) {
    for (int x = 1; x + 1 < w; ++x) {
      bool all = true;
      for (int dy = -1; dy <= 1 && all; ++dy) {
        const std::uint8_t* row = missed.data() + static_cast<size_t>(y + dy) * w + x;
        all = row[-1] && row[0] && row[1];
      }
      q.unexplained_core += all;
    }
  }
  return q;
}

bool PartVerified(const FitQuality& q, int part, const FitVerdictOptions& o) {
  const PartFit& p = q.parts.at(part);
  if (p.visible_pixels < o.min_visible_pixels) return q.unexplained_skin_fraction() <= o.max_unexplained_skin;
  return p.precision() >= o.min_precision;
}

FitVerdict JudgeFit(const FitQuality& q, const FitVerdictOptions& o) {
  for (size_t k = 0; k < q.parts.size(); ++k) {
    if (!PartVerified(q, static_cast<int>(k), o)) return FitVerdict::kBad;
  }
  if (q.explained() < o.min_explained) return FitVerdict::kBad;
  return q.unexplained_core_fraction() <= o.max_unexplained_core ? FitVerdict::kGood : FitVerdict::kSuspect;
}

}  // namespace mbtrack
