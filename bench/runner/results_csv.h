#ifndef NCSFM_BENCH_RUNNER_RESULTS_CSV_H_
#define NCSFM_BENCH_RUNNER_RESULTS_CSV_H_

#include <string>
#include <vector>

#include "bench/runner/sweep.h"

namespace ncsfm {
namespace bench {

// Columns of results.csv, one row per (cell, method):
//   family, N, noise_px, outlier_ratio, method, success_rate, median_rot_err_deg, median_trans_err,
//   median_time_us, p90_rot_err_deg, p90_trans_err, trans_err_unit (rel | deg | rel_perp, scoring.h),
//   rot_err_crb_ratio, trans_err_crb_ratio (median of error / Cramér-Rao bound, crb.h; empty if not computed),
//   timeout_rate, mean_num_candidates, num_trials, camera_class, median_cpu_time_us.
// Failed trials have infinite errors, so a median is "inf" when at least half the trials failed.
std::vector<std::string> ResultsCsvHeader();
std::string FormatResultsCsv(const std::vector<CellResult>& results);

// Columns of trials.csv, one row per (cell, trial, method):
//   family, N, noise_px, outlier_ratio, trial, method, trial_seed, rot_err_deg, trans_err, trans_err_unit,
//   success, timed_out, time_us, cpu_time_us, num_candidates, num_iterations, rot_err_crb_ratio, trans_err_crb_ratio.
std::vector<std::string> TrialsCsvHeader();
std::string FormatTrialsCsv(const SweepConfig& config, const SweepResult& result);

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_RESULTS_CSV_H_
