// A metric against one sweep axis as a PNG, drawn with OpenCV: points joined by a line and the
// 95 % interval as a shaded band. Numeric axes are placed by value, others evenly by label.
// Several lines (detector-only sweeps: one per detector) get their own colours, translucent
// bands and a legend.
#pragma once

#include <string>
#include <vector>

#include "eval/experiment/sweep_metrics.h"

namespace ffd::eval {

struct PlotSeries {
  std::string title, x_label, y_label;
  std::vector<std::string> x_text;  // one per point, in axis order
  std::vector<MetricValue> y;       // value -1: not drawn
};

struct PlotLine {
  std::string label;           // legend text
  std::vector<MetricValue> y;  // one per x value; value -1: not drawn
};

// PNG bytes of the plot (640 x 420 pixels).
std::string RenderMetricPlot(const PlotSeries& series);
// The same frame (series.y unused) with several lines.
std::string RenderMetricPlot(const PlotSeries& frame, const std::vector<PlotLine>& lines);

}  // namespace ffd::eval
