#include "mbtrack/observe/edge_cues.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace mbtrack {

std::string EdgeCueOptions::Validate() const {
  if (!(canny_low >= 0 && canny_high >= canny_low && std::isfinite(canny_high))) {
    return "edge thresholds need 0 <= canny_low <= canny_high";
  }
  if (!(blur_sigma_px >= 0 && blur_sigma_px <= 20)) return "edge blur sigma must be in [0, 20] px";
  return {};
}

Image<std::uint8_t> DetectEdges(const Image<Rgb8>& rgb, const EdgeCueOptions& options) {
  Image<std::uint8_t> out(rgb.width(), rgb.height(), 0);
  if (rgb.empty()) return out;
  const cv::Mat colour(rgb.height(), rgb.width(), CV_8UC3, const_cast<Rgb8*>(rgb.row(0)));
  cv::Mat grey;
  cv::cvtColor(colour, grey, cv::COLOR_RGB2GRAY);
  if (options.blur_sigma_px > 0) cv::GaussianBlur(grey, grey, cv::Size(0, 0), options.blur_sigma_px);
  cv::Mat edges(rgb.height(), rgb.width(), CV_8UC1, out.row(0));
  cv::Canny(grey, edges, options.canny_low, options.canny_high, 3, /*L2gradient=*/true);
  for (std::uint8_t& v : out.pixels()) v = v ? 1 : 0;
  return out;
}

Image<float> EdgeDistance(const Image<std::uint8_t>& edges, float no_edge_px) {
  Image<float> out(edges.width(), edges.height(), no_edge_px);
  if (edges.empty()) return out;
  bool any = false;
  for (std::uint8_t v : edges.pixels()) any |= v != 0;
  if (!any) return out;
  // distanceTransform measures the distance to the nearest zero pixel: invert the edge map.
  cv::Mat not_edge(edges.height(), edges.width(), CV_8UC1);
  for (int y = 0; y < edges.height(); ++y) {
    for (int x = 0; x < edges.width(); ++x) not_edge.at<std::uint8_t>(y, x) = edges(x, y) ? 0 : 1;
  }
  cv::Mat dist(edges.height(), edges.width(), CV_32FC1, out.row(0));
  cv::distanceTransform(not_edge, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  return out;
}

}  // namespace mbtrack
