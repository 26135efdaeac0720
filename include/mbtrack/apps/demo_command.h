// `mbtrack demo`: the README's built-in example. Synthesizes a short RGB-D sequence with ground
// truth, tracks the hand from an automatic initialization, writes the overlay video and the
// accuracy report, and renders the model gallery.
#pragma once

#include <string>
#include <vector>

namespace mbtrack {

struct DemoOptions {
  std::string out_dir = "out/demo";
  int frames = 90;
  int threads = 0;
  int hands = 1;  // 2: two interacting hands at 0.6 m (attachment C)
};

struct DemoOutputs {
  std::string sequence_dir, poses, overlay, report;
  std::string overlay_codec;  // h264, mpeg4 or png (io/overlay.h)
  std::vector<std::string> gallery;
  std::string accuracy;  // the evaluation report
  std::string tracking;  // frames and rates of the tracking run
};

DemoOutputs RunDemo(const DemoOptions& options);

}  // namespace mbtrack
