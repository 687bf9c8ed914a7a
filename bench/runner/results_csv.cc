#include "bench/runner/results_csv.h"

#include "bench/runner/csv.h"

namespace ncsfm {
namespace bench {

std::vector<std::string> ResultsCsvHeader() {
  return {"family",          "N",
          "noise_px",        "outlier_ratio",
          "method",          "success_rate",
          "median_rot_err_deg", "median_trans_err",
          "median_time_us",  "p90_rot_err_deg",
          "p90_trans_err",   "trans_err_unit",
          "rot_err_crb_ratio", "trans_err_crb_ratio",
          "timeout_rate",    "mean_num_candidates",
          "num_trials",      "camera_class",
          "median_cpu_time_us"};
}

std::string FormatResultsCsv(const std::vector<CellResult>& results) {
  std::string csv = CsvRecord(ResultsCsvHeader());
  for (const CellResult& r : results) {
    csv += CsvRecord({FamilyName(r.cell.family), std::to_string(r.cell.num_correspondences),
                      FormatNumber(r.cell.noise_px), FormatNumber(r.cell.outlier_ratio), r.method,
                      FormatNumber(r.success_rate), FormatNumber(r.median_rotation_deg),
                      FormatNumber(r.median_translation), FormatNumber(r.median_time_us),
                      FormatNumber(r.p90_rotation_deg), FormatNumber(r.p90_translation),
                      TranslationErrorUnit(r.translation_kind), FormatNumber(r.median_rotation_crb_ratio),
                      FormatNumber(r.median_translation_crb_ratio), FormatNumber(r.timeout_rate),
                      FormatNumber(r.mean_num_candidates), std::to_string(r.num_trials),
                      CameraClassName(r.camera_class), FormatNumber(r.median_cpu_time_us)});
  }
  return csv;
}

std::vector<std::string> TrialsCsvHeader() {
  return {"family",   "N",         "noise_px",      "outlier_ratio",  "trial",          "method",
          "trial_seed", "rot_err_deg", "trans_err",   "trans_err_unit", "success",        "timed_out",
          "time_us",  "cpu_time_us", "num_candidates", "num_iterations", "rot_err_crb_ratio", "trans_err_crb_ratio"};
}

std::string FormatTrialsCsv(const SweepConfig& config, const SweepResult& result) {
  std::string csv = CsvRecord(TrialsCsvHeader());
  for (const TrialRecord& t : result.trials) {
    const Cell& cell = result.cells[t.cell];
    const TranslationErrorKind kind = TranslationErrorKindFor(FamilyCameraClass(cell.family));
    csv += CsvRecord({FamilyName(cell.family), std::to_string(cell.num_correspondences),
                      FormatNumber(cell.noise_px), FormatNumber(cell.outlier_ratio), std::to_string(t.trial),
                      config.methods[t.method]->name(), std::to_string(t.trial_seed),
                      FormatNumber(t.rotation_deg), FormatNumber(t.translation), TranslationErrorUnit(kind),
                      t.success ? "1" : "0", t.timed_out ? "1" : "0", FormatNumber(t.time_us), FormatNumber(t.cpu_time_us),
                      std::to_string(t.num_candidates), std::to_string(t.num_iterations),
                      FormatNumber(t.rotation_crb_ratio), FormatNumber(t.translation_crb_ratio)});
  }
  return csv;
}

}  // namespace bench
}  // namespace ncsfm
