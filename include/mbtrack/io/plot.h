// Line and scatter plots drawn with OpenCV into PNG files (axes, ticks, labels, legend, error
// bars), for trajectories, experiment tables and curves; no plotting library needed.
#pragma once

#include <string>
#include <vector>

namespace mbtrack {

/// One curve or point set of a plot panel.
struct PlotSeries {
  std::string label;            // In the legend; empty = not listed.
  std::vector<double> x;        // (n)
  std::vector<double> y;        // (n)
  std::vector<double> y_error;  // Empty, or (n) half-heights of error bars.
  unsigned char r = 0, g = 0, b = 0;
  bool line = true;  // Connect the points; else draw markers.
};

/// One panel: axes with titles and its series.
struct PlotPanel {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  bool equal_axes = false;  // Same scale on x and y (image planes, top views).
  bool flip_y = false;      // y grows downwards (image coordinates).
};

/// Panels stacked in a grid of `columns`, each panel_width x panel_height pixels.
struct PlotFigure {
  std::vector<PlotPanel> panels;
  int columns = 1;
  int panel_width = 900;
  int panel_height = 320;
};

/// Draws the figure and writes it as PNG. Throws std::invalid_argument for an empty figure or
/// mismatched series sizes, std::runtime_error naming the file if it cannot be written.
void WritePlotPng(const std::string& path, const PlotFigure& figure);

/// "Nice" tick positions (1, 2, 5 x 10^k steps) covering [lo, hi], about `target` of them.
std::vector<double> NiceTicks(double lo, double hi, int target);

}  // namespace mbtrack
