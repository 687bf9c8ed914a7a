#ifndef NCSFM_BENCH_RUNNER_SVG_PLOT_H_
#define NCSFM_BENCH_RUNNER_SVG_PLOT_H_

#include <optional>
#include <string>
#include <vector>

namespace ncsfm {
namespace bench {

// A minimal line-plot writer producing standalone SVG 1.1 (no plotting dependency).
struct PlotSeries {
  std::string name;
  std::vector<double> x, y;  // same length; points are drawn in the given order
};

struct PlotSpec {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  // Fixed axis ranges (e.g. [0, 1] for success rates); otherwise the data range, padded.
  std::optional<double> x_min, x_max, y_min, y_max;
  std::vector<PlotSeries> series;
  int width = 760, height = 460;
};

// One <polyline> per run of consecutive drawable points of a series and one <circle> per drawable point;
// a point is drawable if both coordinates are finite (and > 0 on a log axis), and an undrawable point breaks
// the line. Axes with ticks and grid lines (1-2-5 steps on linear axes, decades on log axes), axis labels, a
// title and a legend (one entry per series, in order) are always drawn; without drawable points the plot says
// "no data". Text is XML-escaped.
std::string RenderSvg(const PlotSpec& spec);

// XML escaping of &, <, >, " and '.
std::string XmlEscape(const std::string& text);

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_SVG_PLOT_H_
