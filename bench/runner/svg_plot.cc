#include "bench/runner/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace ncsfm {
namespace bench {
namespace {

constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
                                    "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#000000", "#aec7e8"};
constexpr int kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);
constexpr const char* kDashes[] = {"", "6,3", "2,2"};

// Plot-area margins in pixels.
constexpr double kLeft = 78, kRight = 200, kTop = 36, kBottom = 56;

std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", v);
  return buffer;
}

std::string TickLabel(double v, bool log) {
  char buffer[32];
  if (log) {
    const int e = static_cast<int>(std::lround(std::log10(v)));
    if (e >= -2 && e <= 4) {
      std::snprintf(buffer, sizeof(buffer), "%g", std::pow(10.0, e));
    } else {
      std::snprintf(buffer, sizeof(buffer), "1e%d", e);
    }
  } else {
    std::snprintf(buffer, sizeof(buffer), "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  }
  return buffer;
}

// An axis maps data values to pixels, in log10 space for log axes.
struct Axis {
  bool log = false;
  double lo = 0, hi = 1;  // in transformed units
  std::vector<double> ticks;  // in data units

  double Transform(double v) const { return log ? std::log10(v) : v; }
  bool Drawable(double v) const { return std::isfinite(v) && (!log || v > 0.0); }
};

Axis MakeAxis(const std::vector<double>& values, bool log, std::optional<double> fixed_min,
              std::optional<double> fixed_max) {
  Axis axis;
  axis.log = log;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (!axis.Drawable(v)) continue;
    lo = std::min(lo, axis.Transform(v));
    hi = std::max(hi, axis.Transform(v));
  }
  if (fixed_min && axis.Drawable(*fixed_min)) lo = axis.Transform(*fixed_min);
  if (fixed_max && axis.Drawable(*fixed_max)) hi = axis.Transform(*fixed_max);
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    lo = 0.0;
    hi = 1.0;
  }
  if (log) {
    lo = std::floor(lo);
    hi = std::ceil(hi);
    if (hi <= lo) hi = lo + 1.0;
    const int decades = static_cast<int>(hi - lo);
    const int step = std::max(1, (decades + 7) / 8);
    for (int e = static_cast<int>(lo); e <= static_cast<int>(hi); e += step) axis.ticks.push_back(std::pow(10.0, e));
  } else {
    if (hi <= lo) {
      const double pad = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
      lo -= pad;
      hi += pad;
    } else if (!fixed_min || !fixed_max) {
      const double pad = 0.05 * (hi - lo);
      if (!fixed_min) lo -= pad;
      if (!fixed_max) hi += pad;
    }
    // 1-2-5 step giving at most ~8 intervals.
    const double raw = (hi - lo) / 8.0;
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    double step = magnitude;
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
      step = m * magnitude;
      if (step >= raw) break;
    }
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) axis.ticks.push_back(v);
  }
  axis.lo = lo;
  axis.hi = hi;
  return axis;
}

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string RenderSvg(const PlotSpec& spec) {
  std::vector<double> xs, ys;
  for (const PlotSeries& s : spec.series) {
    xs.insert(xs.end(), s.x.begin(), s.x.end());
    ys.insert(ys.end(), s.y.begin(), s.y.end());
  }
  const Axis ax = MakeAxis(xs, spec.log_x, spec.x_min, spec.x_max);
  const Axis ay = MakeAxis(ys, spec.log_y, spec.y_min, spec.y_max);
  const double w = spec.width, h = spec.height;
  const double px0 = kLeft, px1 = w - kRight, py0 = h - kBottom, py1 = kTop;
  auto to_px = [&](double x) { return px0 + (ax.Transform(x) - ax.lo) / (ax.hi - ax.lo) * (px1 - px0); };
  auto to_py = [&](double y) { return py0 + (ay.Transform(y) - ay.lo) / (ay.hi - ay.lo) * (py1 - py0); };

  std::string svg;
  svg += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + std::to_string(spec.width) +
         "\" height=\"" + std::to_string(spec.height) + "\" viewBox=\"0 0 " + std::to_string(spec.width) + " " +
         std::to_string(spec.height) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg += "<rect x=\"0\" y=\"0\" width=\"" + Num(w) + "\" height=\"" + Num(h) + "\" fill=\"white\"/>\n";
  svg += "<text x=\"" + Num(0.5 * (px0 + px1)) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" +
         XmlEscape(spec.title) + "</text>\n";

  // Grid and ticks.
  svg += "<g stroke=\"#dddddd\" stroke-width=\"1\">\n";
  for (double t : ax.ticks) {
    const double x = to_px(t);
    svg += "<line x1=\"" + Num(x) + "\" y1=\"" + Num(py0) + "\" x2=\"" + Num(x) + "\" y2=\"" + Num(py1) + "\"/>\n";
  }
  for (double t : ay.ticks) {
    const double y = to_py(t);
    svg += "<line x1=\"" + Num(px0) + "\" y1=\"" + Num(y) + "\" x2=\"" + Num(px1) + "\" y2=\"" + Num(y) + "\"/>\n";
  }
  svg += "</g>\n<g font-size=\"11\">\n";
  for (double t : ax.ticks) {
    svg += "<text x=\"" + Num(to_px(t)) + "\" y=\"" + Num(py0 + 16) + "\" text-anchor=\"middle\">" +
           XmlEscape(TickLabel(t, ax.log)) + "</text>\n";
  }
  for (double t : ay.ticks) {
    svg += "<text x=\"" + Num(px0 - 6) + "\" y=\"" + Num(to_py(t) + 4) + "\" text-anchor=\"end\">" +
           XmlEscape(TickLabel(t, ay.log)) + "</text>\n";
  }
  svg += "</g>\n";
  svg += "<rect x=\"" + Num(px0) + "\" y=\"" + Num(py1) + "\" width=\"" + Num(px1 - px0) + "\" height=\"" +
         Num(py0 - py1) + "\" fill=\"none\" stroke=\"black\" stroke-width=\"1\"/>\n";
  svg += "<text x=\"" + Num(0.5 * (px0 + px1)) + "\" y=\"" + Num(h - 14) + "\" text-anchor=\"middle\">" +
         XmlEscape(spec.x_label) + "</text>\n";
  svg += "<text x=\"18\" y=\"" + Num(0.5 * (py0 + py1)) + "\" text-anchor=\"middle\" transform=\"rotate(-90 18 " +
         Num(0.5 * (py0 + py1)) + ")\">" + XmlEscape(spec.y_label) + "</text>\n";

  // Data.
  int num_drawn = 0;
  for (size_t s = 0; s < spec.series.size(); ++s) {
    const PlotSeries& series = spec.series[s];
    const std::string color = kPalette[s % kPaletteSize];
    const std::string dash = kDashes[(s / kPaletteSize) % 3];
    const std::string dash_attr = dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"";
    svg += "<g>\n<title>" + XmlEscape(series.name) + "</title>\n";
    std::string points, markers;
    int run = 0;
    auto flush = [&] {
      if (run >= 2) {
        svg += "<polyline fill=\"none\" stroke=\"" + color + "\" stroke-width=\"1.8\"" + dash_attr + " points=\"" +
               points + "\"/>\n";
      }
      points.clear();
      run = 0;
    };
    const size_t n = std::min(series.x.size(), series.y.size());
    for (size_t i = 0; i < n; ++i) {
      const double x = series.x[i], y = series.y[i];
      if (!ax.Drawable(x) || !ay.Drawable(y)) {
        flush();
        continue;
      }
      const std::string px = Num(to_px(x)), py = Num(to_py(y));
      points += (run > 0 ? " " : "") + px + "," + py;
      ++run;
      markers += "<circle cx=\"" + px + "\" cy=\"" + py + "\" r=\"3\" fill=\"" + color + "\"/>\n";
      ++num_drawn;
    }
    flush();
    svg += markers + "</g>\n";
  }
  if (num_drawn == 0) {
    svg += "<text x=\"" + Num(0.5 * (px0 + px1)) + "\" y=\"" + Num(0.5 * (py0 + py1)) +
           "\" text-anchor=\"middle\" fill=\"#888888\">no data</text>\n";
  }

  // Legend.
  svg += "<g font-size=\"11\">\n";
  for (size_t s = 0; s < spec.series.size(); ++s) {
    const double y = py1 + 8 + 16.0 * static_cast<double>(s);
    const std::string color = kPalette[s % kPaletteSize];
    const std::string dash = kDashes[(s / kPaletteSize) % 3];
    svg += "<line x1=\"" + Num(px1 + 12) + "\" y1=\"" + Num(y) + "\" x2=\"" + Num(px1 + 34) + "\" y2=\"" + Num(y) +
           "\" stroke=\"" + color + "\" stroke-width=\"2\"" +
           (dash.empty() ? std::string() : " stroke-dasharray=\"" + dash + "\"") + "/>\n";
    svg += "<text x=\"" + Num(px1 + 40) + "\" y=\"" + Num(y + 4) + "\">" + XmlEscape(spec.series[s].name) +
           "</text>\n";
  }
  svg += "</g>\n</svg>\n";
  return svg;
}

}  // namespace bench
}  // namespace ncsfm
