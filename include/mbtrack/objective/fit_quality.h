// How well a rendered hypothesis explains an observation, in units that mean something on their
// own (unlike E, whose level depends on the data): the share of the observed hand pixels that
// the model explains, the share of each part's visible pixels that the observation confirms,
// and the depth residual. The trackers use it as their verdict after every search: a start is
// accepted only when it is verified, a hand whose fit stays bad is re-initialized, a hand whose
// pixels the observation does not confirm is lost.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/core/image.h"
#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {

/// One part (a hand) of the rendered model.
struct PartFit {
  int visible_pixels = 0;  // pixels where the part is the front surface
  int matched_pixels = 0;  // of them, on observed skin with depth within d_M (or no depth)
  /// matched / visible (0 when not visible).
  double precision() const { return visible_pixels > 0 ? double(matched_pixels) / visible_pixels : 0.0; }
};

struct FitQuality {
  std::vector<PartFit> parts;
  int observed_pixels = 0;   // observed hand pixels with depth
  int explained_pixels = 0;  // of them, covered by a part whose depth agrees within d_M
  int observed_skin = 0;     // observed hand pixels (with or without depth)
  int unexplained_skin = 0;  // of them, covered by no part
  /// Observed hand pixels with depth left unexplained whose 8 neighbours are all unexplained
  /// too (the unexplained set eroded by 3 x 3): a finger or a palm the model misses, without
  /// the slivers along the edges that any model of another hand's shape leaves.
  int unexplained_core = 0;
  double depth_residual_mm = 0;  // mean |o_d - r_d| where both have depth and agree within d_M

  /// explained / observed with depth (1 when nothing is observed with depth).
  double explained() const { return observed_pixels > 0 ? double(explained_pixels) / observed_pixels : 1.0; }
  /// unexplained_core / observed with depth (0 when nothing is observed).
  double unexplained_core_fraction() const {
    return observed_pixels > 0 ? double(unexplained_core) / observed_pixels : 0.0;
  }
  /// unexplained / observed skin (0 when none).
  double unexplained_skin_fraction() const {
    return observed_skin > 0 ? double(unexplained_skin) / observed_skin : 0.0;
  }
};

/// Thresholds of the verdict "this fit explains the observation".
struct FitVerdictOptions {
  /// Of the observed hand pixels with depth: a gross failure below this. Measured
  /// (docs/robustness.md): correct fits explain 0.89-0.97 of a real hand mesh's pixels in most
  /// views, down to 0.7 when the mesh's wrist shows beyond the model's palm; fits with a finger
  /// or the orientation wrong 0.75-0.89. So this alone cannot tell them apart...
  double min_explained = 0.6;
  /// ... the unexplained core tells most: at most 0.002 of the observed pixels for correct fits
  /// in most views, 0.003-0.063 (median 0.03) for wrong ones. Above it the fit is suspect: the
  /// tracker compares it with a fresh start before trusting it (a real hand whose wrist the
  /// model does not cover stays suspect, and the comparison keeps it).
  double max_unexplained_core = 0.01;
  double min_precision = 0.70;  // of each visible part's pixels
  /// Fewer visible pixels than this: the part is hidden and judged by the unexplained skin.
  int min_visible_pixels = 12;
  double max_unexplained_skin = 0.3;
  /// A tracked fit whose E exceeds this many times the median E of the recent good frames is
  /// doubtful too (0 = off): a hand slipping into a wrong basin while the other hand and its own
  /// visible pixels keep the pixel counts good (ObjectiveTrend, track/hand_search.h).
  double max_objective_jump = 0;

  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// Compares a rendering (labels + depth, e.g. RenderImages on the observation tile's camera)
/// with the observation: `depth_mm` (o_d, 0 = none) and `skin` (o_s, nonzero = hand), all the
/// same size. `label_part` maps each label to 1 + its part index (0 = not a part, e.g. an
/// object); `parts` is the number of parts. Throws std::invalid_argument on mismatched sizes.
FitQuality MeasureFit(const RenderedImages& rendered, const Image<float>& depth_mm, const Image<std::uint8_t>& skin,
                      std::span<const std::uint8_t, 256> label_part, int parts, double clamp_mm);

/// Whether part `part` fits: visible and confirmed (precision), or hidden while the skin is
/// explained by the others.
bool PartVerified(const FitQuality& q, int part, const FitVerdictOptions& options);

enum class FitVerdict {
  kGood,     // every part verified, the observation explained, no unexplained core
  kSuspect,  // plausible, but an unexplained core: a finger or the palm may be wrong
  kBad,      // a part not confirmed, or too little of the observation explained
};
FitVerdict JudgeFit(const FitQuality& q, const FitVerdictOptions& options);

}  // namespace mbtrack
