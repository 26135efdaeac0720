// `mbtrack plot`: line plots of a tab-separated experiment table (the TSVs our experiment
// scripts print), so every figure in docs/ is reproducible from its table without a plotting
// library.
#pragma once

#include <string>
#include <vector>

namespace mbtrack {

struct PlotCommandOptions {
  std::string tsv_path;
  std::string out_path;             // PNG
  std::string x;                    // column of the x axis (numeric)
  std::string y;                    // column of the y axis (numeric; rows with "-" are skipped)
  std::vector<std::string> series;  // columns whose values name a curve (one curve per value combination)
  std::vector<std::string> panels;  // columns whose values make one panel each
  std::vector<std::string> where;   // "column=value" filters, all must hold
  std::string title;
  std::string x_label, y_label;  // default: the column names
  int columns = 2;               // panels per row
};

/// Reads the table, draws the figure, returns a one-line summary. Throws std::runtime_error
/// naming the file, line or column for a bad table, an unknown column or a non-number.
std::string RunPlot(const PlotCommandOptions& options);

}  // namespace mbtrack
