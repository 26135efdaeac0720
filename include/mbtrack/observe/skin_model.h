// The skin-colour model of Argyros & Lourakis (ECCV 2004), as used by attachment B §2.1: a
// Bayesian classifier on chrominance. Histograms of the (Cb, Cr) chrominance of skin and
// non-skin pixels give P(c | skin) and P(c | non-skin); with a prior P(skin), Bayes' rule gives
// P(skin | c) for every chrominance bin, looked up per pixel.
//
// Chrominance is BT.601 full-range YCbCr (as in JPEG): Cb = 128 - 0.168736 R - 0.331264 G +
// 0.5 B, Cr = 128 + 0.5 R - 0.418688 G - 0.081312 B, normalised for intensity: scaling R, G, B
// by k scales Y, Cb - 128 and Cr - 128 alike, so (Cb, Cr) is moved to what it would be at the
// reference luma 156 (the middle of the luma range of Hsu et al.'s skin cluster): c* = 128 +
// (c - 128) * 156 / max(Y, 52). Shaded and lit skin then land in the same bins; the gain is
// capped at 3 so the chrominance of dark, noisy pixels is not blown up. bin = floor(c* * bins /
// 256).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/core/image.h"

namespace mbtrack {

/// An 8-bit colour pixel: r, g, b (colour images throughout mbtrack).
using Rgb8 = std::array<std::uint8_t, 3>;

/// Intensity-normalised chrominance of a colour: (Cb*, Cr*) in [0, 256).
std::array<float, 2> Chrominance(const Rgb8& c);
/// BT.601 luma Y in [0, 255].
float Luma(const Rgb8& c);

/// Counts (or densities) of skin and non-skin pixels per chrominance bin. Plain data.
struct SkinHistograms {
  int bins = 32;                // per axis; bin (cb, cr) is at index cb * bins + cr
  std::vector<double> skin;     // (bins x bins)
  std::vector<double> nonskin;  // (bins x bins)

  /// Empty histograms of `bins` x `bins` (2..256) bins.
  static SkinHistograms Empty(int bins);
  /// Empty when valid: bins in [2, 256], both histograms of bins^2 finite non-negative values
  /// with a positive total. Else a message.
  std::string Validate() const;
  /// Bin index of a colour.
  int BinOf(const Rgb8& c) const;
  /// Adds every pixel of `image`: to `skin` where mask != 0, else to `nonskin`. Throws
  /// std::invalid_argument if the sizes differ.
  void Add(const Image<Rgb8>& image, const Image<std::uint8_t>& mask);
  /// Blurs both histograms with a Gaussian of sigma_bins (fills gaps left by little training
  /// data); sigma_bins = 0 leaves them as they are.
  void Blur(double sigma_bins);
};

/// An immutable skin model: histograms, prior and the P(skin | bin) table. Thread-safe.
class SkinModel {
 public:
  /// skin_prior in (0, 1): P(skin) of a pixel. Throws std::invalid_argument for invalid
  /// histograms or prior.
  SkinModel(SkinHistograms histograms, double skin_prior);

  const SkinHistograms& histograms() const { return histograms_; }
  double skin_prior() const { return skin_prior_; }
  int bins() const { return histograms_.bins; }

  /// P(skin | chrominance of c) = P(c|s) P(s) / (P(c|s) P(s) + P(c|n) P(n)); 0 for a bin seen
  /// in neither histogram.
  float Probability(const Rgb8& c) const { return posterior_[histograms_.BinOf(c)]; }
  /// Probability() of every pixel, 0 where the luma is below `min_luma`: one loop in the
  /// model's translation unit, so the colour conversion is inlined (a frame costs a few
  /// milliseconds instead of ~10 with a call per pixel). out.size() must be in.size().
  void Probabilities(std::span<const Rgb8> in, int min_luma, std::span<float> out) const;
  /// Per pixel, 2 where Probabilities() would give a value > t_max, else 1 where > t_min, else
  /// 0 (compared as doubles, like a float image against double thresholds): the hysteresis
  /// levels in one pass, without the float image. out.size() must be in.size().
  void Levels(std::span<const Rgb8> in, int min_luma, double t_min, double t_max, std::span<std::uint8_t> out) const;
  /// The table entry of bin (cb_bin, cr_bin).
  float ProbabilityOfBin(int cb_bin, int cr_bin) const { return posterior_[cb_bin * histograms_.bins + cr_bin]; }

 private:
  SkinHistograms histograms_;
  double skin_prior_;
  std::vector<float> posterior_;  // (bins x bins)
};

/// Options of TrainSkinModel.
struct SkinTrainOptions {
  int bins = 32;
  /// Gaussian blur of the histograms, in bins.
  double blur_sigma_bins = 1.0;
  /// P(skin); <= 0 means the fraction of skin pixels in the training masks (Argyros & Lourakis).
  double skin_prior = 0.0;
  /// When > 0, the published prior (PublishedSkinPriorHistograms) is added, scaled to this many
  /// pseudo-pixels per histogram, so colours the images lack keep a sensible answer.
  double prior_pseudo_pixels = 0.0;

  /// Empty when valid, else a message.
  std::string Validate() const;
};

/// Trains a model from colour images and binary masks (nonzero = skin), pairwise of equal size.
/// Throws std::invalid_argument for invalid options, unequal counts or sizes, or no skin or no
/// non-skin pixel at all.
SkinModel TrainSkinModel(std::span<const Image<Rgb8>> images, std::span<const Image<std::uint8_t>> masks,
                         const SkinTrainOptions& options);

/// Histograms (densities summing to 1 each) built from published chrominance statistics, for
/// use without training images. Skin: a Gaussian-like density whose 2-sigma contour is the
/// elliptical skin cluster in CbCr of Hsu, Abdel-Mottaleb & Jain ("Face detection in color
/// images", IEEE PAMI 24(5), 2002: centre (109.38, 152.02), theta = 2.53 rad, semi-axes 25.39
/// and 14.03, offset (1.60, 2.41)), which the authors fitted to their skin training samples.
/// Non-skin: the chrominance of everyday scenes, concentrated near grey, as a Gaussian of
/// sigma 15 at (128, 128) plus a uniform floor holding 10% of the mass.
SkinHistograms PublishedSkinPriorHistograms(int bins);

/// P(skin) of the default model.
inline constexpr double kDefaultSkinPrior = 0.2;
/// The default model: PublishedSkinPriorHistograms(64) with kDefaultSkinPrior. The file
/// data/skin/default_skin_model.json holds the same model (`mbtrack skin train --prior-only`).
SkinModel DefaultSkinModel();

}  // namespace mbtrack
