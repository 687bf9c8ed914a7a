#include "bench/runner/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ncsfm {
namespace bench {

double Percentile(std::vector<double> values, double p) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }), values.end());
  if (values.empty() || !(p >= 0.0 && p <= 100.0)) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1.0) * p / 100.0;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  const double frac = h - static_cast<double>(lo);
  if (frac == 0.0 || lo == hi) return values[lo];
  if (std::isinf(values[hi]) || std::isinf(values[lo])) return std::numeric_limits<double>::infinity();
  return values[lo] + frac * (values[hi] - values[lo]);
}

double Median(const std::vector<double>& values) { return Percentile(values, 50.0); }

double Mean(const std::vector<double>& values) {
  double sum = 0.0;
  int count = 0;
  for (double v : values) {
    if (std::isnan(v)) continue;
    sum += v;
    ++count;
  }
  return count > 0 ? sum / count : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace bench
}  // namespace ncsfm
