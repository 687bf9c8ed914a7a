#include "bench/runner/markdown_report.h"

#include <cmath>
#include <cstdio>

#include "bench/runner/csv.h"

namespace ncsfm {
namespace bench {
namespace {

std::string Cell3(double v) {
  if (std::isnan(v)) return "-";
  return FormatNumber(v, 3);
}

std::string Percent(double v) {
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "%.0f%%", 100.0 * v);
  return buffer;
}

std::string Row(const std::vector<std::string>& cells) {
  std::string row = "|";
  for (const std::string& c : cells) row += " " + c + " |";
  return row + "\n";
}

}  // namespace

std::string FormatMarkdownReport(const SweepConfig& config, const SweepResult& result, const ReportContext& context) {
  std::string md = "# ncsfm_bench report\n\n";
  for (const std::string& line : context.header_lines) md += "- " + line + "\n";
  char buffer[512];
  std::snprintf(buffer, sizeof(buffer),
                "- %d trials per cell; success = rotation error < %g deg and translation error < %g (rel, "
                "rel_perp) or < %g deg (deg)\n",
                config.trials, config.thresholds.max_rotation_deg, config.thresholds.max_translation_rel,
                config.thresholds.max_translation_dir_deg);
  md += buffer;
  md +=
      "- Errors are of the candidate closest to the ground truth; a trial without a pose counts as an infinite "
      "error (\"inf\" = at least half (median) or 10% (p90) of the trials failed).\n"
      "- Translation error unit per family: rel = |t_est - t| / |t|; deg = angle of t (central-finite, scale "
      "not observable); rel_perp = |dt_perp| / |t| in the canonical frame (central-infinite, where the rotation "
      "error is max(|d alpha|, |d gamma|)).\n"
      "- rot/CRB, trans/CRB: median over trials of error / Cramér-Rao bound of the gold-standard problem (about "
      "0.7-0.9 for an efficient estimator; \"-\" where no bound is computed: noiseless or orthographic).\n"
      "- Times per call include the conversion of the rays into the method's own types: wall clock, and CPU "
      "time of the thread (robust to a loaded machine). \"timeouts\": calls stopped at the time limit (failures).\n\n";

  for (Family family : config.families) {
    const char* unit = TranslationErrorUnit(TranslationErrorKindFor(FamilyCameraClass(family)));
    md += std::string("## ") + FamilyName(family) + " (" + CameraClassName(FamilyCameraClass(family)) + ")\n\n";
    md += Row({"N", "noise px", "outliers", "method", "success", "rot med (deg)", "rot p90 (deg)",
               std::string("trans med (") + unit + ")", std::string("trans p90 (") + unit + ")", "time med (us)",
               "cpu med (us)", "timeouts", "rot/CRB", "trans/CRB"});
    md += "|---:|---:|---:|:---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const CellResult& r : result.results) {
      if (r.cell.family != family) continue;
      md += Row({std::to_string(r.cell.num_correspondences), FormatNumber(r.cell.noise_px, 3),
                 FormatNumber(r.cell.outlier_ratio, 3), r.method, Percent(r.success_rate),
                 Cell3(r.median_rotation_deg), Cell3(r.p90_rotation_deg), Cell3(r.median_translation),
                 Cell3(r.p90_translation), Cell3(r.median_time_us), Cell3(r.median_cpu_time_us),
                 Percent(r.timeout_rate), Cell3(r.median_rotation_crb_ratio),
                 Cell3(r.median_translation_crb_ratio)});
    }
    std::string links;
    const std::string suffix = std::string("_") + FamilyName(family) + ".svg";
    for (const std::string& file : context.plot_files) {
      if (file.size() > suffix.size() && file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0) {
        links += (links.empty() ? "" : " · ") + std::string("[") + file + "](" + file + ")";
      }
    }
    if (!links.empty()) md += "\nPlots: " + links + "\n";
    md += "\n";
  }
  return md;
}

}  // namespace bench
}  // namespace ncsfm
