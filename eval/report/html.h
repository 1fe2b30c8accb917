// Pieces of a self-contained HTML report: escaping, data URIs, tables, and line plots drawn as
// inline SVG (no script, no network: the page opens from a file).
#pragma once

#include <string>
#include <vector>

namespace ffd::eval::report {

// Text safe inside HTML elements and attribute values.
std::string Escape(const std::string& text);
// "data:<mime>;base64,..." of `bytes`.
std::string DataUri(const std::string& bytes, const std::string& mime);
// "%.3f"-style formatting; a negative value (the code base's "undefined") gives "n/a".
std::string Fixed(double value, int digits = 3);
// A time in seconds, "12.34 s".
std::string Seconds(double t);
// "0.933 [0.702, 0.988]"
std::string WithInterval(double value, double lo, double hi, int digits = 3);

// A table; cells are HTML (escape text first). `classes[r]` styles row r ("fail", "ok", "").
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> classes;
  std::string Html() const;
};

// One line of a plot: points joined in x order, an optional interval band (lo/hi empty: none).
struct SvgLine {
  std::string label;  // legend text; "" = none
  std::vector<double> x, y, lo, hi;
  bool dashed = false;
};

struct SvgPlotFrame {
  std::string title, x_label, y_label;
  double y_min = 0, y_max = 1;
  int width = 460, height = 300;  // px
};

// An inline <svg> line plot; the x range spans the lines' points. Throws std::invalid_argument
// when a line's vectors differ in length.
std::string SvgPlot(const SvgPlotFrame& frame, const std::vector<SvgLine>& lines);

// A page: the <head> with the report's style sheet, then the body built by the caller.
std::string Page(const std::string& title, const std::string& body);

}  // namespace ffd::eval::report
