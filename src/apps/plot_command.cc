#include "mbtrack/apps/plot_command.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "mbtrack/apps/cli.h"
#include "mbtrack/io/plot.h"

namespace mbtrack {
namespace {

std::vector<std::string> SplitTabs(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, '\t')) out.push_back(cell);
  if (!line.empty() && line.back() == '\t') out.emplace_back();
  return out;
}

std::string Join(const std::vector<std::string>& values, const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < values.size(); ++i) s += (s.empty() ? "" : ", ") + names[i] + " " + values[i];
  return s;
}

// Distinguishable colours for up to eight curves, then repeating.
constexpr unsigned char kColours[8][3] = {{31, 119, 180},  {214, 39, 40}, {44, 160, 44},   {255, 127, 14},
                                          {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127}};

}  // namespace

std::string RunPlot(const PlotCommandOptions& o) {
  std::ifstream in(o.tsv_path);
  if (!in) throw std::runtime_error(o.tsv_path + ": cannot open file");
  std::string line;
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') header = SplitTabs(line);
  }
  if (header.empty()) throw std::runtime_error(o.tsv_path + ": no header line");
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::runtime_error(o.tsv_path + ": no column \"" + name + "\"");
    return static_cast<int>(it - header.begin());
  };
  const int xc = column(o.x), yc = column(o.y);
  std::vector<int> series_cols, panel_cols;
  for (const auto& s : o.series) series_cols.push_back(column(s));
  for (const auto& p : o.panels) panel_cols.push_back(column(p));
  std::vector<std::pair<int, std::string>> filters;
  for (const auto& w : o.where) {
    const auto eq = w.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("--where must be column=value, got \"" + w + "\"");
    filters.emplace_back(column(w.substr(0, eq)), w.substr(eq + 1));
  }
  // panel key -> series key -> points
  std::map<std::vector<std::string>, std::map<std::vector<std::string>, std::vector<std::pair<double, double>>>> data;
  int rows = 0;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    const auto cells = SplitTabs(line);
    if (cells.size() != header.size()) {
      throw std::runtime_error(o.tsv_path + ":" + std::to_string(number) + ": " + std::to_string(cells.size()) +
                               " cells, the header has " + std::to_string(header.size()));
    }
    bool keep = true;
    for (const auto& [c, v] : filters) keep &= cells[c] == v;
    if (!keep || cells[yc] == "-" || cells[yc].empty()) continue;
    double x = 0, y = 0;
    try {
      x = std::stod(cells[xc]);
      y = std::stod(cells[yc]);
    } catch (const std::exception&) {
      throw std::runtime_error(o.tsv_path + ":" + std::to_string(number) + ": \"" + cells[xc] + "\" / \"" + cells[yc] +
                               "\" is not a number");
    }
    std::vector<std::string> pk, sk;
    for (int c : panel_cols) pk.push_back(cells[c]);
    for (int c : series_cols) sk.push_back(cells[c]);
    data[pk][sk].emplace_back(x, y);
    ++rows;
  }
  if (rows == 0) throw std::runtime_error(o.tsv_path + ": no rows to plot (check --where)");
  PlotFigure figure;
  figure.columns = std::max(1, std::min(o.columns, static_cast<int>(data.size())));
  figure.panel_width = 640;
  figure.panel_height = 360;
  for (auto& [pk, curves] : data) {
    PlotPanel panel;
    panel.title = o.title + (pk.empty() ? "" : (o.title.empty() ? "" : ": ") + Join(pk, o.panels));
    panel.x_label = o.x_label.empty() ? o.x : o.x_label;
    panel.y_label = o.y_label.empty() ? o.y : o.y_label;
    int k = 0;
    for (auto& [sk, points] : curves) {
      std::sort(points.begin(), points.end());
      PlotSeries s;
      s.label = Join(sk, o.series);
      for (const auto& [x, y] : points) {
        s.x.push_back(x);
        s.y.push_back(y);
      }
      s.r = kColours[k % 8][0];
      s.g = kColours[k % 8][1];
      s.b = kColours[k % 8][2];
      ++k;
      panel.series.push_back(std::move(s));
    }
    figure.panels.push_back(std::move(panel));
  }
  WritePlotPng(o.out_path, figure);
  return "plot: " + o.out_path + " (" + std::to_string(figure.panels.size()) + " panels, " + std::to_string(rows) +
         " points)";
}

void RegisterPlotCommand(CLI::App* app) {
  auto o = std::make_shared<PlotCommandOptions>();
  CLI::App* p = app->add_subcommand("plot", "Line plots of a tab-separated experiment table into a PNG");
  p->add_option("--tsv", o->tsv_path, "Table: a header line, then tab-separated rows ('#' lines skipped)")->required();
  p->add_option("--out", o->out_path, "Output PNG")->required();
  p->add_option("--x", o->x, "Column of the x axis")->required();
  p->add_option("--y", o->y, "Column of the y axis")->required();
  p->add_option("--series", o->series, "Columns naming the curves (comma-separated)")->delimiter(',');
  p->add_option("--panels", o->panels, "Columns making one panel per value (comma-separated)")->delimiter(',');
  p->add_option("--where", o->where, "Keep only rows with column=value (repeatable)");
  p->add_option("--title", o->title, "Title (prefix of each panel's)");
  p->add_option("--x-label", o->x_label, "x axis title (default: the column)");
  p->add_option("--y-label", o->y_label, "y axis title (default: the column)");
  p->add_option("--columns", o->columns, "Panels per row");
  p->callback([o] { std::printf("%s\n", RunPlot(*o).c_str()); });
}

}  // namespace mbtrack
