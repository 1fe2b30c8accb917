#include "eval/report/html.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace ffd::eval::report {
namespace {

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", x);
  return buf;
}

std::string Tick(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", x);
  return buf;
}

const char* kPalette[] = {"#1f6fb4", "#e07b1a", "#2d9a3e", "#c0392b", "#8e44ad", "#7f7f7f"};

}  // namespace

std::string Escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string DataUri(const std::string& bytes, const std::string& mime) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out = "data:" + mime + ";base64,";
  out.reserve(out.size() + (bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = (static_cast<uint8_t>(bytes[i]) << 16) |
                       (static_cast<uint8_t>(bytes[i + 1]) << 8) |
                       static_cast<uint8_t>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(v >> s) & 63];
  }
  if (i < bytes.size()) {
    uint32_t v = static_cast<uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<uint8_t>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string Fixed(double value, int digits) {
  if (value < 0 || !std::isfinite(value)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, value);
  return buf;
}

std::string Seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f s", t);
  return buf;
}

std::string WithInterval(double value, double lo, double hi, int digits) {
  if (value < 0) return "n/a";
  return Fixed(value, digits) + " [" + Fixed(lo, digits) + ", " + Fixed(hi, digits) + "]";
}

std::string Table::Html() const {
  std::string out = "<table><thead><tr>";
  for (const std::string& h : header) out += "<th>" + h + "</th>";
  out += "</tr></thead><tbody>";
  for (size_t r = 0; r < rows.size(); ++r) {
    const std::string cls = r < classes.size() ? classes[r] : "";
    out += cls.empty() ? "<tr>" : "<tr class=\"" + cls + "\">";
    for (const std::string& cell : rows[r]) out += "<td>" + cell + "</td>";
    out += "</tr>";
  }
  return out + "</tbody></table>\n";
}

std::string SvgPlot(const SvgPlotFrame& f, const std::vector<SvgLine>& lines) {
  double x_lo = INFINITY, x_hi = -INFINITY;
  for (const SvgLine& l : lines) {
    if (l.y.size() != l.x.size() || (!l.lo.empty() && l.lo.size() != l.x.size()) ||
        (!l.hi.empty() && l.hi.size() != l.x.size()))
      throw std::invalid_argument("plot '" + f.title + "': line '" + l.label +
                                  "' has vectors of different lengths");
    for (double x : l.x) {
      x_lo = std::min(x_lo, x);
      x_hi = std::max(x_hi, x);
    }
  }
  if (!std::isfinite(x_lo)) x_lo = 0, x_hi = 1;
  if (x_hi - x_lo < 1e-12) x_lo -= 0.5, x_hi += 0.5;
  const double left = 52, right = 12, top = 28, bottom = 40;
  const double w = f.width - left - right, h = f.height - top - bottom;
  auto px = [&](double x) { return left + (x - x_lo) / (x_hi - x_lo) * w; };
  auto py = [&](double y) {
    const double c = std::clamp(y, f.y_min, f.y_max);
    return top + (1 - (c - f.y_min) / (f.y_max - f.y_min)) * h;
  };
  std::string s = "<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
                  std::to_string(f.width) + "\" height=\"" + std::to_string(f.height) +
                  "\" viewBox=\"0 0 " + std::to_string(f.width) + " " + std::to_string(f.height) +
                  "\">";
  s += "<text x=\"4\" y=\"16\" class=\"title\">" + Escape(f.title) + "</text>";
  for (int i = 0; i <= 4; ++i) {  // y grid
    const double y = f.y_min + (f.y_max - f.y_min) * i / 4;
    s += "<line x1=\"" + Num(left) + "\" x2=\"" + Num(left + w) + "\" y1=\"" + Num(py(y)) +
         "\" y2=\"" + Num(py(y)) + "\" class=\"grid\"/>";
    s += "<text x=\"" + Num(left - 6) + "\" y=\"" + Num(py(y) + 4) + "\" class=\"tick\" " +
         "text-anchor=\"end\">" + Tick(y) + "</text>";
  }
  for (int i = 0; i <= 4; ++i) {  // x ticks
    const double x = x_lo + (x_hi - x_lo) * i / 4;
    s += "<text x=\"" + Num(px(x)) + "\" y=\"" + Num(top + h + 16) +
         "\" class=\"tick\" text-anchor=\"middle\">" + Tick(x) + "</text>";
  }
  s += "<rect x=\"" + Num(left) + "\" y=\"" + Num(top) + "\" width=\"" + Num(w) + "\" height=\"" +
       Num(h) + "\" class=\"frame\"/>";
  s += "<text x=\"" + Num(left + w / 2) + "\" y=\"" + std::to_string(f.height - 6) +
       "\" class=\"label\" text-anchor=\"middle\">" + Escape(f.x_label) + "</text>";
  s += "<text transform=\"translate(12," + Num(top + h / 2) +
       ") rotate(-90)\" class=\"label\" text-anchor=\"middle\">" + Escape(f.y_label) + "</text>";
  for (size_t k = 0; k < lines.size(); ++k) {
    const SvgLine& l = lines[k];
    const std::string colour = kPalette[k % 6];
    std::vector<size_t> order(l.x.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return l.x[a] < l.x[b]; });
    if (!l.lo.empty() && order.size() >= 2) {
      std::string band;
      for (size_t i : order) band += Num(px(l.x[i])) + "," + Num(py(l.hi[i])) + " ";
      for (auto it = order.rbegin(); it != order.rend(); ++it)
        band += Num(px(l.x[*it])) + "," + Num(py(l.lo[*it])) + " ";
      s += "<polygon points=\"" + band + "\" fill=\"" + colour + "\" fill-opacity=\"0.18\"/>";
    }
    std::string path;
    for (size_t i : order) path += Num(px(l.x[i])) + "," + Num(py(l.y[i])) + " ";
    s += "<polyline points=\"" + path + "\" fill=\"none\" stroke=\"" + colour +
         "\" stroke-width=\"2\"" + (l.dashed ? " stroke-dasharray=\"5 3\"" : "") + "/>";
    if (order.size() <= 40)
      for (size_t i : order) {
        if (!l.lo.empty())
          s += "<line x1=\"" + Num(px(l.x[i])) + "\" x2=\"" + Num(px(l.x[i])) + "\" y1=\"" +
               Num(py(l.lo[i])) + "\" y2=\"" + Num(py(l.hi[i])) + "\" stroke=\"" + colour + "\"/>";
        s += "<circle cx=\"" + Num(px(l.x[i])) + "\" cy=\"" + Num(py(l.y[i])) +
             "\" r=\"3\" fill=\"" + colour + "\"/>";
      }
    if (!l.label.empty()) {
      const double ly = top + 14 + 15 * static_cast<double>(k);
      s += "<line x1=\"" + Num(left + w - 160) + "\" x2=\"" + Num(left + w - 140) + "\" y1=\"" +
           Num(ly - 4) + "\" y2=\"" + Num(ly - 4) + "\" stroke=\"" + colour +
           "\" stroke-width=\"2\"" + (l.dashed ? " stroke-dasharray=\"5 3\"" : "") + "/>";
      s += "<text x=\"" + Num(left + w - 134) + "\" y=\"" + Num(ly) + "\" class=\"tick\">" +
           Escape(l.label) + "</text>";
    }
  }
  return s + "</svg>";
}

std::string Page(const std::string& title, const std::string& body) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
         "<link rel=\"icon\" href=\"data:,\">"
         "<title>" +
         Escape(title) +
         "</title><style>\n"
         "body{font:14px/1.45 system-ui,sans-serif;margin:24px auto;max-width:1200px;"
         "padding:0 16px;color:#222}\n"
         "h1{font-size:22px;margin-bottom:4px}h2{font-size:18px;margin-top:28px;"
         "border-bottom:1px solid #ddd}h3{font-size:15px;margin-bottom:4px}\n"
         "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ddd;"
         "padding:3px 8px;text-align:left;vertical-align:top}th{background:#f3f3f3}\n"
         "tr.fail td{background:#fde8e6}tr.ok td{background:#eef8ee}\n"
         ".badge{display:inline-block;padding:0 6px;margin:1px;border-radius:8px;font-size:12px;"
         "background:#eee}.badge.success{background:#cdeccd}.badge.fail{background:#f7c9c3}\n"
         ".verdict{font-size:18px;font-weight:bold;padding:6px 10px;display:inline-block}"
         ".verdict.fail{background:#f7c9c3}.verdict.ok{background:#cdeccd}\n"
         ".muted{color:#777}.plots{display:flex;flex-wrap:wrap;gap:12px}"
         ".scroll{overflow:auto;max-height:480px}.plots figure{margin:0}"
         ".plots figure img{max-width:560px}\n"
         ".gallery{border:1px solid #ddd;padding:8px 12px;margin:12px 0}"
         ".frames{display:flex;flex-wrap:wrap;gap:8px}.frames figure{margin:0}"
         ".frames img{max-width:380px;height:auto;border:1px solid #ccc}"
         "figcaption{font-size:12px;color:#555}\n"
         "svg.plot{background:#fff;border:1px solid #eee}svg .title{font-size:13px;"
         "font-weight:bold}svg .tick{font-size:11px;fill:#444}svg .label{font-size:12px}"
         "svg .grid{stroke:#eee}svg .frame{fill:none;stroke:#888}\n"
         "video{max-width:100%;border:1px solid #ccc}ol.events{margin:4px 0 8px 0}\n"
         "</style></head><body>\n" +
         body + "\n</body></html>\n";
}

}  // namespace ffd::eval::report
