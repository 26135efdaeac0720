// Skin detection in a colour frame (attachment B §2.1 after Argyros & Lourakis 2004): per-pixel
// P(skin | colour) from a SkinModel, hysteresis thresholding (pixels above t_max seed regions
// that grow over connected pixels above t_min), then the largest blob, dilated by a disc
// (r = 5 in the paper) as a conservative estimate of the hand's extent. Masks are 0/1.
#pragma once

#include <cstdint>
#include <string>

#include "mbtrack/core/image.h"
#include "mbtrack/observe/skin_model.h"

namespace mbtrack {

struct SkinDetectorOptions {
  double t_max = 0.5;   // P(skin) of seed pixels
  double t_min = 0.15;  // P(skin) of pixels a region may grow over (<= t_max)
  /// Pixels darker than this luma are never skin: their chrominance is mostly sensor noise.
  int min_luma = 20;
  bool keep_largest_blob = true;
  /// With keep_largest_blob: how many of the largest blobs are kept (2 for two hands), each
  /// at least min_blob_fraction of the largest one's area (drops skin-coloured specks).
  int blobs = 1;
  double min_blob_fraction = 0.05;
  int dilation_radius_px = 5;  // 0 = no dilation

  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// P(skin | colour) per pixel.
Image<float> SkinProbability(const SkinModel& model, const Image<Rgb8>& rgb, int min_luma = 0);

/// 1 where probability > t_min and 8-connected to a pixel with probability > t_max.
Image<std::uint8_t> HysteresisThreshold(const Image<float>& probability, double t_min, double t_max);

/// The largest 8-connected component of the nonzero pixels (0/1; ties: the one met first in
/// row-major order); an all-zero mask stays all zero.
Image<std::uint8_t> KeepLargestBlob(const Image<std::uint8_t>& mask);
/// The `count` largest 8-connected components (0/1), each of at least `min_fraction` of the
/// largest one's area; ties as KeepLargestBlob.
Image<std::uint8_t> KeepLargestBlobs(const Image<std::uint8_t>& mask, int count, double min_fraction = 0);

/// HysteresisThreshold then KeepLargestBlobs(count, min_fraction) in one labelling (count 0 =
/// every seeded region): `levels` 0 below t_min, 1 above, 2 above t_max (SkinModel::Levels). The
/// hysteresis output's regions are exactly the 8-connected regions of levels >= 1 that hold a
/// level-2 pixel, so one connected-components pass finds them and their areas; the result is
/// identical to the two-step chain, ties included (tested).
Image<std::uint8_t> SeededRegions(const Image<std::uint8_t>& levels, int count, double min_fraction = 0);

/// Dilation of the nonzero pixels by a disc of radius `radius_px` (0/1 output).
Image<std::uint8_t> DilateDisc(const Image<std::uint8_t>& mask, int radius_px);

/// The whole chain: probability, hysteresis, optionally the largest blob(s) and the dilation.
/// Throws std::invalid_argument for invalid options.
Image<std::uint8_t> DetectSkin(const SkinModel& model, const Image<Rgb8>& rgb, const SkinDetectorOptions& options);

/// Agreement of a detected mask with a true one (nonzero = skin).
struct MaskAgreement {
  std::int64_t true_positives = 0, false_positives = 0, false_negatives = 0;
  double precision() const;  // TP / (TP + FP), 1 when nothing was detected
  double recall() const;     // TP / (TP + FN), 1 when there is nothing to find
};
/// Throws std::invalid_argument if the sizes differ.
MaskAgreement CompareMasks(const Image<std::uint8_t>& detected, const Image<std::uint8_t>& truth);

}  // namespace mbtrack
