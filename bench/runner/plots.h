#ifndef NCSFM_BENCH_RUNNER_PLOTS_H_
#define NCSFM_BENCH_RUNNER_PLOTS_H_

#include <string>
#include <vector>

#include "bench/runner/svg_plot.h"
#include "bench/runner/sweep.h"

namespace ncsfm {
namespace bench {

struct NamedPlot {
  std::string file_name;  // e.g. "rot_err_vs_noise_rig.svg"
  PlotSpec spec;
};

// The standard plots of a sweep, per family (one series per method; cells off the slice are ignored):
//   rot_err_vs_noise_<family>.svg    median rotation error (deg, log) vs noise (px), at base N and outlier ratio;
//   trans_err_vs_noise_<family>.svg  median translation error (log) vs noise, same slice;
//   success_vs_outliers_<family>.svg success rate vs outlier ratio, at base N and noise;
//   time_vs_n_<family>.svg           median CPU time per call (us; robust to the machine's load) vs N, log-log,
//                                    at base noise and outlier ratio.
// A plot whose slice has fewer than two x values is skipped.
std::vector<NamedPlot> MakeStandardPlots(const SweepConfig& config, const SweepResult& result);

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_PLOTS_H_
