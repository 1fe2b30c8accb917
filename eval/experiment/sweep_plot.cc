#include "eval/experiment/sweep_plot.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace ffd::eval {
namespace {

constexpr int kWidth = 640, kHeight = 420;
constexpr int kLeft = 70, kRight = 20, kTop = 60, kBottom = 70;

bool ParseAll(const std::vector<std::string>& text, std::vector<double>* out) {
  for (const auto& t : text) {
    char* end = nullptr;
    const double x = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0' || !std::isfinite(x)) return false;
    out->push_back(x);
  }
  return true;
}

void Text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.45,
          cv::Scalar color = {40, 40, 40}) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, 1, cv::LINE_AA);
}

std::string Fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", x);
  return buf;
}

}  // namespace

std::string RenderMetricPlot(const PlotSeries& s) { return RenderMetricPlot(s, {{"", s.y}}); }

std::string RenderMetricPlot(const PlotSeries& s, const std::vector<PlotLine>& lines) {
  for (const PlotLine& line : lines)
    if (s.x_text.size() != line.y.size())
      throw std::invalid_argument("plot: " + std::to_string(s.x_text.size()) + " x values but " +
                                  std::to_string(line.y.size()) + " y values");
  cv::Mat img(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));  // BGR
  const int plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  std::vector<double> xs;
  const bool numeric = ParseAll(s.x_text, &xs) && !xs.empty();
  if (!numeric) {
    xs.clear();
    for (size_t i = 0; i < s.x_text.size(); ++i) xs.push_back(static_cast<double>(i));
  }
  double x_lo = xs.empty() ? 0 : xs[0], x_hi = x_lo;
  for (double x : xs) {
    x_lo = std::min(x_lo, x);
    x_hi = std::max(x_hi, x);
  }
  if (x_hi - x_lo < 1e-12) {
    x_lo -= 0.5;
    x_hi += 0.5;
  }
  const double pad = 0.05 * (x_hi - x_lo);
  x_lo -= pad;
  x_hi += pad;
  auto px = [&](double x) { return kLeft + static_cast<int>((x - x_lo) / (x_hi - x_lo) * plot_w); };
  auto py = [&](double y) {
    return kTop + static_cast<int>((1 - y) * plot_h);
  };  // metrics in [0, 1]

  // Grid, axes and ticks.
  for (int i = 0; i <= 5; ++i) {
    const double y = i / 5.0;
    cv::line(img, {kLeft, py(y)}, {kLeft + plot_w, py(y)}, {230, 230, 230}, 1);
    Text(img, Fmt(y), {kLeft - 40, py(y) + 5});
  }
  cv::rectangle(img, {kLeft, kTop}, {kLeft + plot_w, kTop + plot_h}, {80, 80, 80}, 1);
  auto x_tick = [&](double x, const std::string& text) {
    cv::line(img, {px(x), kTop + plot_h}, {px(x), kTop + plot_h + 5}, {80, 80, 80}, 1);
    const std::string label = text.size() > 10 ? text.substr(0, 10) : text;
    Text(img, label, {px(x) - 4 * static_cast<int>(label.size()), kTop + plot_h + 22});
  };
  if (numeric && xs.size() > 6) {
    // Many numbers (a random sweep's draws crowd together): six evenly spaced ticks, so labels
    // never overlap.
    for (int i = 0; i <= 5; ++i) {
      const double x = x_lo + pad + (x_hi - x_lo - 2 * pad) * i / 5.0;
      x_tick(x, Fmt(x));
    }
  } else {
    const size_t step = std::max<size_t>(1, xs.size() / 10);  // at most ~10 tick labels
    for (size_t i = 0; i < xs.size(); i += step) x_tick(xs[i], s.x_text[i]);
  }
  Text(img, s.x_label, {kLeft, kHeight - 18}, 0.5);
  Text(img, s.y_label, {8, kTop - 14}, 0.5);
  // The title shrinks to fit the width (long axis keys and sweep names).
  int baseline = 0;
  const int title_w = cv::getTextSize(s.title, cv::FONT_HERSHEY_SIMPLEX, 0.55, 1, &baseline).width;
  Text(img, s.title, {8, 22}, std::min(0.55, 0.55 * (kWidth - 16) / std::max(1, title_w)),
       {0, 0, 0});

  // Per line: band (defined points, in x order), blended so bands under others stay visible;
  // then every line and its markers on top.
  static const cv::Scalar kPalette[] = {{180, 110, 30}, {40, 120, 230}, {60, 160, 60},
                                        {50, 50, 200},  {170, 80, 150}, {120, 120, 120}};
  const double band_alpha = lines.size() > 1 ? 0.22 : 1.0;
  std::vector<std::vector<size_t>> orders;
  for (size_t l = 0; l < lines.size(); ++l) {
    const std::vector<MetricValue>& y = lines[l].y;
    std::vector<size_t> order;
    for (size_t i = 0; i < xs.size(); ++i)
      if (y[i].value >= 0) order.push_back(i);
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return xs[a] < xs[b]; });
    orders.push_back(order);
    if (order.size() < 2) continue;
    std::vector<cv::Point> band;
    for (size_t i : order) band.push_back({px(xs[i]), py(y[i].hi >= 0 ? y[i].hi : y[i].value)});
    for (auto it = order.rbegin(); it != order.rend(); ++it)
      band.push_back({px(xs[*it]), py(y[*it].lo >= 0 ? y[*it].lo : y[*it].value)});
    const cv::Scalar colour = kPalette[l % 6];
    const cv::Scalar light = lines.size() > 1 ? colour : cv::Scalar(245, 220, 195);
    cv::Mat layer = img.clone();
    cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{band}, light, cv::LINE_AA);
    cv::addWeighted(layer, band_alpha, img, 1 - band_alpha, 0, img);
  }
  for (size_t l = 0; l < lines.size(); ++l) {
    const std::vector<MetricValue>& y = lines[l].y;
    const cv::Scalar colour = kPalette[l % 6];
    const std::vector<size_t>& order = orders[l];
    for (size_t k = 0; k < order.size(); ++k) {
      const size_t i = order[k];
      if (y[i].lo >= 0 && y[i].hi >= 0)  // error bar, visible for a single point too
        cv::line(img, {px(xs[i]), py(y[i].lo)}, {px(xs[i]), py(y[i].hi)},
                 lines.size() > 1 ? colour : cv::Scalar(200, 160, 120), 1);
      if (k > 0) {
        const size_t j = order[k - 1];
        cv::line(img, {px(xs[j]), py(y[j].value)}, {px(xs[i]), py(y[i].value)}, colour, 2,
                 cv::LINE_AA);
      }
      cv::circle(img, {px(xs[i]), py(y[i].value)}, 4, colour, cv::FILLED, cv::LINE_AA);
    }
    if (!lines[l].label.empty()) {  // legend, top right inside the plot
      const int ly = kTop + 16 + 18 * static_cast<int>(l), lx = kLeft + plot_w - 150;
      cv::line(img, {lx, ly - 4}, {lx + 24, ly - 4}, colour, 2, cv::LINE_AA);
      Text(img, lines[l].label.substr(0, 18), {lx + 30, ly});
    }
  }
  std::vector<uint8_t> png;
  if (!cv::imencode(".png", img, png)) throw std::runtime_error("plot: PNG encoding failed");
  return {png.begin(), png.end()};
}

}  // namespace ffd::eval
