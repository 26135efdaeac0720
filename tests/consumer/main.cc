// Renders the default right hand 500 mm in front of a Kinect-like camera and prints how many
// pixels it covers and where its middle fingertip is: proof that the installed headers and
// libraries work from another project.
#include <cstdio>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/model/hand_model.h"
#include "mbtrack/render/tile_renderer.h"

int main() {
  const mbtrack::HandDecoder decoder{mbtrack::HandModel(mbtrack::HandSpec::Default(), mbtrack::Side::kRight)};
  std::vector<double> params(mbtrack::kHandParams, 0.0);
  params[2] = 500;  // palm centre 500 mm in front of the camera
  params[3] = 1;    // identity orientation
  std::vector<mbtrack::Primitive> primitives(decoder.num_primitives());
  decoder.Decode(params, primitives);
  const mbtrack::Camera camera;  // 640x480, Kinect v1 intrinsics
  const mbtrack::RenderedImages images = mbtrack::RenderImages(primitives, camera);
  long pixels = 0;
  for (std::uint8_t label : images.labels.pixels()) pixels += label != 0;
  std::printf("hand_pixels: %ld\n", pixels);
  return pixels > 1000 ? 0 : 1;
}
