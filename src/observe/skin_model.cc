#include "mbtrack/observe/skin_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mbtrack/core/simd.h"

namespace mbtrack {
namespace {

double Total(const std::vector<double>& h) {
  double s = 0;
  for (double v : h) s += v;
  return s;
}

// Separable Gaussian blur of a bins x bins histogram, zero outside.
void BlurHistogram(std::vector<double>* h, int bins, double sigma) {
  const int r = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> kernel(2 * r + 1);
  for (int i = -r; i <= r; ++i) kernel[i + r] = std::exp(-0.5 * i * i / (sigma * sigma));
  std::vector<double> tmp(h->size(), 0.0);
  for (int a = 0; a < bins; ++a)
    for (int b = 0; b < bins; ++b)
      for (int k = -r; k <= r; ++k)
        if (a + k >= 0 && a + k < bins) tmp[a * bins + b] += kernel[k + r] * (*h)[(a + k) * bins + b];
  std::fill(h->begin(), h->end(), 0.0);
  for (int a = 0; a < bins; ++a)
    for (int b = 0; b < bins; ++b)
      for (int k = -r; k <= r; ++k)
        if (b + k >= 0 && b + k < bins) (*h)[a * bins + b] += kernel[k + r] * tmp[a * bins + b + k];
}

// The level of each pixel: `level[bin]`, or `dark` below min_luma. Branch-free over int32 so both
// clones vectorise it, gathers included (core/simd.h): the gather runs on every pixel (a load
// under a condition is a branch), and `out` is restrict (a byte store may alias anything). The
// file is compiled without multiply-add contraction, so the AVX2 clone bins every colour
// exactly like BinOf (tested on all 2^24 colours).
MBTRACK_SIMD_CLONES
void LevelsOfPixels(const SkinHistograms& histograms, const std::int32_t* __restrict level, std::int32_t dark,
                    float min_luma, const Rgb8* __restrict in, std::uint8_t* __restrict out, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    const std::int32_t binned = level[histograms.BinOf(in[i])];  // loaded on every pixel: no branch
    out[i] = static_cast<std::uint8_t>(Luma(in[i]) >= min_luma ? binned : dark);
  }
}

}  // namespace

std::array<float, 2> Chrominance(const Rgb8& c) {
  constexpr float kReferenceLuma = 156.0f, kMaxGain = 3.0f;
  const float r = c[0], g = c[1], b = c[2];
  const float gain = kReferenceLuma / std::max(Luma(c), kReferenceLuma / kMaxGain);
  const float cb = (-0.168736f * r - 0.331264f * g + 0.5f * b) * gain;
  const float cr = (0.5f * r - 0.418688f * g - 0.081312f * b) * gain;
  return {std::clamp(128.0f + cb, 0.0f, 255.99f), std::clamp(128.0f + cr, 0.0f, 255.99f)};
}

float Luma(const Rgb8& c) { return 0.299f * c[0] + 0.587f * c[1] + 0.114f * c[2]; }

SkinHistograms SkinHistograms::Empty(int bins) {
  SkinHistograms h;
  h.bins = bins;
  h.skin.assign(static_cast<size_t>(bins) * bins, 0.0);
  h.nonskin.assign(static_cast<size_t>(bins) * bins, 0.0);
  return h;
}

std::string SkinHistograms::Validate() const {
  if (bins < 2 || bins > 256) return "skin histogram bins must be in [2, 256], got " + std::to_string(bins);
  const size_t n = static_cast<size_t>(bins) * bins;
  if (skin.size() != n || nonskin.size() != n) {
    return "skin histograms must have bins^2 = " + std::to_string(n) + " values each";
  }
  for (const auto* h : {&skin, &nonskin}) {
    for (double v : *h) {
      if (!std::isfinite(v) || v < 0) return "skin histogram values must be finite and non-negative";
    }
  }
  if (!(Total(skin) > 0)) return "the skin histogram is empty";
  if (!(Total(nonskin) > 0)) return "the non-skin histogram is empty";
  return {};
}

int SkinHistograms::BinOf(const Rgb8& c) const {
  const auto [cb, cr] = Chrominance(c);
  const int i = std::clamp(static_cast<int>(cb * bins * (1.0f / 256.0f)), 0, bins - 1);
  const int j = std::clamp(static_cast<int>(cr * bins * (1.0f / 256.0f)), 0, bins - 1);
  return i * bins + j;
}

void SkinModel::Probabilities(std::span<const Rgb8> in, int min_luma, std::span<float> out) const {
  if (in.size() != out.size()) throw std::invalid_argument("SkinModel::Probabilities: sizes differ");
  const auto luma = static_cast<float>(min_luma);
  for (size_t i = 0; i < in.size(); ++i) {
    out[i] = Luma(in[i]) >= luma ? posterior_[histograms_.BinOf(in[i])] : 0.0f;
  }
}

void SkinModel::Levels(std::span<const Rgb8> in, int min_luma, double t_min, double t_max,
                       std::span<std::uint8_t> out) const {
  if (in.size() != out.size()) throw std::invalid_argument("SkinModel::Levels: sizes differ");
  // The level depends on the bin alone: one table lookup per pixel.
  std::vector<std::int32_t> level(posterior_.size());
  for (size_t b = 0; b < level.size(); ++b) {
    const double p = posterior_[b];
    level[b] = (p > t_min) + (p > t_max);
  }
  // A pixel below min_luma has probability 0 (level 0 unless a threshold is negative).
  const std::int32_t dark = (0.0 > t_min) + (0.0 > t_max);
  LevelsOfPixels(histograms_, level.data(), dark, static_cast<float>(min_luma), in.data(), out.data(), in.size());
}

void SkinHistograms::Add(const Image<Rgb8>& image, const Image<std::uint8_t>& mask) {
  if (image.width() != mask.width() || image.height() != mask.height()) {
    throw std::invalid_argument("image is " + std::to_string(image.width()) + "x" + std::to_string(image.height()) +
                                " but its mask is " + std::to_string(mask.width()) + "x" +
                                std::to_string(mask.height()));
  }
  const auto px = image.pixels();
  const auto m = mask.pixels();
  for (size_t i = 0; i < px.size(); ++i) (m[i] ? skin : nonskin)[BinOf(px[i])] += 1.0;
}

void SkinHistograms::Blur(double sigma_bins) {
  if (sigma_bins <= 0) return;
  BlurHistogram(&skin, bins, sigma_bins);
  BlurHistogram(&nonskin, bins, sigma_bins);
}

SkinModel::SkinModel(SkinHistograms histograms, double skin_prior)
    : histograms_(std::move(histograms)), skin_prior_(skin_prior) {
  if (auto msg = histograms_.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  if (!(skin_prior > 0 && skin_prior < 1)) {
    throw std::invalid_argument("skin prior must be in (0, 1), got " + std::to_string(skin_prior));
  }
  const double ns = Total(histograms_.skin), nn = Total(histograms_.nonskin);
  posterior_.resize(histograms_.skin.size());
  for (size_t i = 0; i < posterior_.size(); ++i) {
    const double s = histograms_.skin[i] / ns * skin_prior;
    const double n = histograms_.nonskin[i] / nn * (1.0 - skin_prior);
    posterior_[i] = s + n > 0 ? static_cast<float>(s / (s + n)) : 0.0f;
  }
}

std::string SkinTrainOptions::Validate() const {
  if (bins < 2 || bins > 256) return "bins must be in [2, 256], got " + std::to_string(bins);
  if (!(blur_sigma_bins >= 0 && blur_sigma_bins <= 16)) return "blur sigma must be in [0, 16] bins";
  if (!(skin_prior < 1) || std::isnan(skin_prior)) return "skin prior must be < 1 (<= 0: from the data)";
  if (!(prior_pseudo_pixels >= 0) || !std::isfinite(prior_pseudo_pixels)) {
    return "prior pseudo-pixels must be finite and >= 0";
  }
  return {};
}

SkinModel TrainSkinModel(std::span<const Image<Rgb8>> images, std::span<const Image<std::uint8_t>> masks,
                         const SkinTrainOptions& o) {
  if (auto msg = o.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  if (images.size() != masks.size()) {
    throw std::invalid_argument("need one mask per image, got " + std::to_string(images.size()) + " images and " +
                                std::to_string(masks.size()) + " masks");
  }
  SkinHistograms h = SkinHistograms::Empty(o.bins);
  for (size_t i = 0; i < images.size(); ++i) {
    try {
      h.Add(images[i], masks[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("training pair " + std::to_string(i + 1) + ": " + e.what());
    }
  }
  const double skin_pixels = Total(h.skin), nonskin_pixels = Total(h.nonskin);
  if (o.prior_pseudo_pixels == 0 && (skin_pixels == 0 || nonskin_pixels == 0)) {
    throw std::invalid_argument(skin_pixels == 0 ? "the masks mark no skin pixel"
                                                 : "the masks mark every pixel as skin");
  }
  h.Blur(o.blur_sigma_bins);
  if (o.prior_pseudo_pixels > 0) {
    const SkinHistograms prior = PublishedSkinPriorHistograms(o.bins);
    for (size_t i = 0; i < h.skin.size(); ++i) {
      h.skin[i] += o.prior_pseudo_pixels * prior.skin[i];
      h.nonskin[i] += o.prior_pseudo_pixels * prior.nonskin[i];
    }
  }
  double p = o.skin_prior;
  if (p <= 0) {
    p = skin_pixels + nonskin_pixels > 0 ? skin_pixels / (skin_pixels + nonskin_pixels) : kDefaultSkinPrior;
    p = std::clamp(p, 1e-4, 1 - 1e-4);
  }
  return SkinModel(std::move(h), p);
}

SkinHistograms PublishedSkinPriorHistograms(int bins) {
  if (bins < 2 || bins > 256) throw std::invalid_argument("bins must be in [2, 256]");
  SkinHistograms h = SkinHistograms::Empty(bins);
  // Hsu et al. 2002, Eq. 7-8: the cluster in (Cb, Cr) rotated by theta about its centre.
  constexpr double kCx = 109.38, kCy = 152.02, kTheta = 2.53, kEcx = 1.60, kEcy = 2.41;
  constexpr double kA = 25.39, kB = 14.03;
  constexpr double kGreySigma = 15.0, kFloorMass = 0.10;
  const double c = std::cos(kTheta), s = std::sin(kTheta);
  double skin_total = 0, grey_total = 0;
  for (int i = 0; i < bins; ++i) {
    const double cb = (i + 0.5) * 256.0 / bins;
    for (int j = 0; j < bins; ++j) {
      const double cr = (j + 0.5) * 256.0 / bins;
      const double x = c * (cb - kCx) + s * (cr - kCy), y = -s * (cb - kCx) + c * (cr - kCy);
      const double r2 = (x - kEcx) * (x - kEcx) / (kA * kA) + (y - kEcy) * (y - kEcy) / (kB * kB);
      // The ellipse is the 2-sigma contour: density exp(-r^2 / (2 * (1/2)^2)).
      h.skin[i * bins + j] = std::exp(-2.0 * r2);
      const double g2 = ((cb - 128) * (cb - 128) + (cr - 128) * (cr - 128)) / (kGreySigma * kGreySigma);
      h.nonskin[i * bins + j] = std::exp(-0.5 * g2);
      skin_total += h.skin[i * bins + j];
      grey_total += h.nonskin[i * bins + j];
    }
  }
  const double floor = kFloorMass / (static_cast<double>(bins) * bins);
  for (size_t k = 0; k < h.skin.size(); ++k) {
    h.skin[k] /= skin_total;
    h.nonskin[k] = (1 - kFloorMass) * h.nonskin[k] / grey_total + floor;
  }
  return h;
}

SkinModel DefaultSkinModel() { return SkinModel(PublishedSkinPriorHistograms(64), kDefaultSkinPrior); }

}  // namespace mbtrack
