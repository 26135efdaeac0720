#include "mbtrack/io/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "mbtrack/io/file_output.h"

namespace mbtrack {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kGrid(225, 225, 225);

std::string TickLabel(double v, double step) {
  char buf[32];
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

void DrawPanel(cv::Mat& img, const cv::Rect& area, const PlotPanel& panel) {
  // Data range over every point (and error bar) of every series.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const PlotSeries& s : panel.series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      const double e = s.y_error.empty() ? 0.0 : s.y_error[i];
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i] - e);
      y1 = std::max(y1, s.y[i] + e);
    }
  }
  if (!(x0 <= x1)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  auto widen = [](double& lo, double& hi) {
    if (hi - lo < 1e-12) {
      lo -= 0.5;
      hi += 0.5;
    }
    const double pad = 0.04 * (hi - lo);
    lo -= pad;
    hi += pad;
  };
  widen(x0, x1);
  widen(y0, y1);
  const cv::Rect plot(area.x + 80, area.y + 46, area.width - 110, area.height - 96);
  if (panel.equal_axes) {
    // Grow the tighter range so one data unit spans the same pixels on both axes.
    const double sx = (x1 - x0) / plot.width, sy = (y1 - y0) / plot.height;
    if (sx > sy) {
      const double c = 0.5 * (y0 + y1), h = 0.5 * sx * plot.height;
      y0 = c - h, y1 = c + h;
    } else {
      const double c = 0.5 * (x0 + x1), h = 0.5 * sy * plot.width;
      x0 = c - h, x1 = c + h;
    }
  }
  auto px = [&](double x) { return plot.x + (x - x0) / (x1 - x0) * plot.width; };
  auto py = [&](double y) {
    const double f = (y - y0) / (y1 - y0);
    return panel.flip_y ? plot.y + f * plot.height : plot.y + (1 - f) * plot.height;
  };
  auto pt = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(px(x))), static_cast<int>(std::lround(py(y))));
  };
  // Grid, ticks and tick labels.
  const std::vector<double> xt = NiceTicks(x0, x1, 8), yt = NiceTicks(y0, y1, 6);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1, ys = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (double t : xt) {
    const int x = static_cast<int>(std::lround(px(t)));
    cv::line(img, {x, plot.y}, {x, plot.y + plot.height}, kGrid, 1);
    const std::string label = TickLabel(t, xs);
    const cv::Size sz = cv::getTextSize(label, kFont, 0.42, 1, nullptr);
    cv::putText(img, label, {x - sz.width / 2, plot.y + plot.height + 18}, kFont, 0.42, kInk, 1, cv::LINE_AA);
  }
  for (double t : yt) {
    const int y = static_cast<int>(std::lround(py(t)));
    cv::line(img, {plot.x, y}, {plot.x + plot.width, y}, kGrid, 1);
    const std::string label = TickLabel(t, ys);
    const cv::Size sz = cv::getTextSize(label, kFont, 0.42, 1, nullptr);
    cv::putText(img, label, {plot.x - sz.width - 6, y + 5}, kFont, 0.42, kInk, 1, cv::LINE_AA);
  }
  cv::rectangle(img, plot, kInk, 1);
  // Titles.
  cv::putText(img, panel.title, {plot.x, area.y + 18}, kFont, 0.5, kInk, 1, cv::LINE_AA);
  const cv::Size xl = cv::getTextSize(panel.x_label, kFont, 0.45, 1, nullptr);
  cv::putText(img, panel.x_label, {plot.x + plot.width / 2 - xl.width / 2, area.y + area.height - 12}, kFont, 0.45,
              kInk, 1, cv::LINE_AA);
  cv::putText(img, panel.y_label, {area.x + 6, plot.y - 10}, kFont, 0.45, kInk, 1, cv::LINE_AA);
  // Series, clipped to the plot box.
  for (const PlotSeries& s : panel.series) {
    const cv::Scalar colour(s.b, s.g, s.r);
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const cv::Point p = pt(s.x[i], s.y[i]);
      if (s.line && i > 0 && std::isfinite(s.x[i - 1]) && std::isfinite(s.y[i - 1])) {
        cv::Point a = pt(s.x[i - 1], s.y[i - 1]), b = p;
        if (cv::clipLine(plot, a, b)) cv::line(img, a, b, colour, 2, cv::LINE_AA);
      }
      if (!s.line && plot.contains(p)) cv::circle(img, p, 2, colour, cv::FILLED, cv::LINE_AA);
      if (!s.y_error.empty()) {
        cv::Point a = pt(s.x[i], s.y[i] - s.y_error[i]), b = pt(s.x[i], s.y[i] + s.y_error[i]);
        if (cv::clipLine(plot, a, b)) {
          cv::line(img, a, b, colour, 1, cv::LINE_AA);
          cv::line(img, {a.x - 4, a.y}, {a.x + 4, a.y}, colour, 1, cv::LINE_AA);
          cv::line(img, {b.x - 4, b.y}, {b.x + 4, b.y}, colour, 1, cv::LINE_AA);
        }
        if (plot.contains(p)) cv::circle(img, p, 3, colour, cv::FILLED, cv::LINE_AA);
      }
    }
  }
  // Legend in one row above the plot box, right-aligned, so it never hides data.
  int right = plot.x + plot.width;
  for (auto it = panel.series.rbegin(); it != panel.series.rend(); ++it) {
    const PlotSeries& s = *it;
    if (s.label.empty()) continue;
    const cv::Scalar colour(s.b, s.g, s.r);
    const cv::Size sz = cv::getTextSize(s.label, kFont, 0.42, 1, nullptr);
    const int y = plot.y - 10;
    const int x = right - sz.width - 28;
    if (s.line) {
      cv::line(img, {x, y - 4}, {x + 20, y - 4}, colour, 2, cv::LINE_AA);
    } else {
      cv::circle(img, {x + 10, y - 4}, 3, colour, cv::FILLED, cv::LINE_AA);
    }
    cv::putText(img, s.label, {x + 25, y}, kFont, 0.42, kInk, 1, cv::LINE_AA);
    right = x - 14;
  }
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) ticks.push_back(t);
  return ticks;
}

void WritePlotPng(const std::string& path, const PlotFigure& figure) {
  if (figure.panels.empty() || figure.columns < 1) {
    throw std::invalid_argument("plot " + path + ": no panels");
  }
  for (const PlotPanel& p : figure.panels) {
    for (const PlotSeries& s : p.series) {
      if (s.x.size() != s.y.size() || (!s.y_error.empty() && s.y_error.size() != s.y.size())) {
        throw std::invalid_argument("plot " + path + ": series '" + s.label + "' has mismatched sizes");
      }
    }
  }
  const int n = static_cast<int>(figure.panels.size());
  const int rows = (n + figure.columns - 1) / figure.columns;
  cv::Mat img(rows * figure.panel_height, figure.columns * figure.panel_width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int i = 0; i < n; ++i) {
    const cv::Rect area((i % figure.columns) * figure.panel_width, (i / figure.columns) * figure.panel_height,
                        figure.panel_width, figure.panel_height);
    DrawPanel(img, area, figure.panels[i]);
  }
  std::vector<std::uint8_t> png;
  try {
    if (!cv::imencode(".png", img, png)) png.clear();
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot encode PNG: " + e.what());
  }
  if (png.empty()) throw std::runtime_error(path + ": cannot encode PNG");
  WritePngBytes(path, png);
}

}  // namespace mbtrack
