#ifndef NCSFM_BENCH_RUNNER_STATISTICS_H_
#define NCSFM_BENCH_RUNNER_STATISTICS_H_

#include <vector>

namespace ncsfm {
namespace bench {

// Percentile p in [0, 100] with linear interpolation between order statistics (the "linear" method of
// numpy.percentile / R type 7): for sorted x_0..x_{n-1}, position h = (n - 1) p / 100, value
// x_floor(h) + (h - floor(h)) (x_ceil(h) - x_floor(h)). NaN values are ignored; +inf counts as the largest value
// (a failed trial), and an interpolation that touches it is +inf. Returns NaN if no value is left.
double Percentile(std::vector<double> values, double p);
// Percentile(values, 50): the mean of the two middle values for an even count.
double Median(const std::vector<double>& values);
// Mean of the non-NaN values; NaN if none.
double Mean(const std::vector<double>& values);

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_STATISTICS_H_
