#include "mbtrack/render/batch_renderer.h"

#include <stdexcept>
#include <string>

#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

int MaxTilePixels(std::span<const Camera> views) {
  int max_pixels = 0;
  for (const Camera& v : views) {
    const Intrinsics& k = v.intrinsics;
    if (k.width < 1 || k.height < 1 || k.width > 4096 || k.height > 4096) {
      throw std::invalid_argument("tile size must be in [1, 4096], got " + std::to_string(k.width) + "x" +
                                  std::to_string(k.height));
    }
    max_pixels = std::max(max_pixels, k.width * k.height);
  }
  return max_pixels;
}

}  // namespace

BatchRenderer::BatchRenderer(std::shared_ptr<const Decoder> decoder, ThreadTeam* team)
    : decoder_(std::move(decoder)), team_(team), scratch_(team->num_threads()) {}

void BatchRenderer::Render(std::span<const double> params, std::span<const Camera> views, const TileSink& sink,
                           const HypothesisSink& per_hypothesis) {
  const int d = decoder_->num_params();
  if (params.size() % d != 0) {
    throw std::invalid_argument("BatchRenderer: params size " + std::to_string(params.size()) +
                                " is not a multiple of " + std::to_string(d));
  }
  const int n = static_cast<int>(params.size() / d);
  const int max_pixels = MaxTilePixels(views);
  for (Scratch& s : scratch_) {  // sized once; reused by every later batch of the same shape
    s.primitives.resize(decoder_->num_primitives());
    s.spheres.resize(decoder_->num_spheres());
    if (static_cast<int>(s.keys.size()) < max_pixels) s.keys.resize(max_pixels);
    s.pixel_tests = 0;
  }
  team_->ParallelFor(n, 1, [&](int begin, int end, int slot) {
    Scratch& s = scratch_[slot];
    for (int i = begin; i < end; ++i) {
      const auto p = params.subspan(static_cast<size_t>(i) * d, d);
      if (per_hypothesis) {
        decoder_->DecodeWithSpheres(p, s.primitives, s.spheres);
        per_hypothesis(i, s.spheres, slot);
      } else {
        decoder_->Decode(p, s.primitives);
      }
      for (int j = 0; j < static_cast<int>(views.size()); ++j) {
        const Intrinsics& k = views[j].intrinsics;
        const auto keys = std::span(s.keys).first(static_cast<size_t>(k.width) * k.height);
        TileRows drawn;
        s.pixel_tests += RenderTile(s.primitives, views[j], keys, RasterChunk::kAuto, &drawn);
        sink(i, j, TileView{k.width, k.height, keys, drawn}, slot);
      }
    }
  });
  last_pixel_tests_ = 0;
  for (const Scratch& s : scratch_) last_pixel_tests_ += s.pixel_tests;
}

void BatchRenderer::RenderToBuffer(std::span<const double> params, std::span<const Camera> views,
                                   std::vector<std::uint32_t>* out) {
  const int max_pixels = MaxTilePixels(views);
  const size_t n = params.size() / decoder_->num_params();
  out->assign(n * views.size() * max_pixels, kBackgroundKey);
  Render(params, views, [&](int i, int j, const TileView& tile, int) {
    std::copy(tile.keys.begin(), tile.keys.end(),
              out->begin() + (static_cast<size_t>(i) * views.size() + j) * max_pixels);
  });
}

}  // namespace mbtrack
