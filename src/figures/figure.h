#pragma once
// Figure files: panels of renders composed into one page (cairo), and line/bar plots (gnuplot).
// Every figure is written as <base>.pdf (for the paper) and <base>.png (for quick looks) of the same
// layout; plots also write the plotted numbers as <base>.csv. Each file is written atomically.
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "figures/render.h"

namespace pr {

struct Panel {
  Image image;
  std::string title;  // drawn centred above the image
};

// A vertical colour scale drawn right of the panel grid (one scale shared by all panels).
struct ColorbarSpec {
  std::string colormap = "viridis";
  double vmin = 0.0, vmax = 1.0;
  std::string label;  // drawn beside the bar, e.g. "heat response (normalised)"
};

// Lays `panels` out row by row in `columns` columns (cells sized to the largest panel), with
// `caption_line` under the grid (empty = none) and an optional colour bar. Writes base.pdf and
// base.png; PDF units are points, one point per image pixel. Throws InvalidInputError on bad input.
void write_panel_grid(const std::filesystem::path& base, const std::vector<Panel>& panels, int columns,
                      const std::string& caption_line, const ColorbarSpec* colorbar = nullptr);

// Page size (PNG pixels = PDF points) that write_panel_grid gives these inputs.
std::pair<int, int> panel_grid_size(const std::vector<Panel>& panels, int columns, bool has_caption,
                                    bool has_colorbar);

// PNG bytes of an image, and back (decode_png throws InvalidInputError on bytes that are not a PNG).
std::string encode_png(const Image& image);
Image decode_png(const std::string& bytes);

// A left-to-right flow of boxes joined by arrows (fig:protocol-audit): each stage a titled box
// with detail lines, and notes (e.g. measured effects) printed under it. Writes base.pdf and
// base.png. Throws InvalidInputError when there are no stages.
struct FlowStage {
  std::string title;
  std::vector<std::string> lines;
  std::vector<std::string> notes;
};
void write_flow_diagram(const std::filesystem::path& base, const std::vector<FlowStage>& stages,
                        const std::string& caption_line);

struct PlotSeries {
  std::string name;  // legend entry
  std::vector<double> x, y;
};

struct PlotSpec {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  bool log_x = false, log_y = false;
  double y_min = NAN, y_max = NAN;  // NAN = gnuplot's automatic range
  int width = 640, height = 440;    // PNG pixels; the PDF has the same aspect at 5 inches wide
};

// Lines with points, one per series, and a legend. Writes base.pdf, base.png and base.csv
// (columns series,x,y). Throws InvalidInputError on mismatched x/y, ExternalToolError (with
// gnuplot's stderr) when gnuplot fails or is missing.
void write_line_plot(const std::filesystem::path& base, const PlotSpec& spec);
// Several line plots on one page (gnuplot multiplot), row by row in `columns` columns; each
// panel's width/height fields are ignored, the page is width×height PNG pixels. base.csv has the
// columns panel,series,x,y (panel = the panel's title).
void write_line_plot_grid(const std::filesystem::path& base, const std::vector<PlotSpec>& panels, int columns,
                          int width, int height);

// One facet of a grouped bar chart: for each category (e.g. a method) one bar per series
// (e.g. "native", "fair"). values[s][c] is series s at category c; NAN leaves the bar out.
struct BarPanel {
  std::string title;  // e.g. the dataset
  std::vector<std::string> categories;
  std::vector<std::string> series;
  std::vector<std::vector<double>> values;
};

struct BarPlotSpec {
  std::string title, y_label;
  std::vector<BarPanel> panels;  // drawn side by side, sharing the y range and the legend
  double y_min = NAN,
         y_max = NAN;           // NAN = from 0 (or the data minimum if negative) to 5% above the data maximum
  int width = 0, height = 440;  // PNG pixels; width 0 = 420 per panel
};

// Grouped bars (fig:native-fair: methods × {native, fair}, one panel per dataset). Writes
// base.pdf, base.png and base.csv (columns panel,category,series,value).
void write_bar_plot(const std::filesystem::path& base, const BarPlotSpec& spec);

}  // namespace pr
