#ifndef NCSFM_BENCH_RUNNER_MARKDOWN_REPORT_H_
#define NCSFM_BENCH_RUNNER_MARKDOWN_REPORT_H_

#include <string>
#include <vector>

#include "bench/runner/sweep.h"

namespace ncsfm {
namespace bench {

// Free-form facts for the report header (command line, machine, ...), one bullet each.
struct ReportContext {
  std::vector<std::string> header_lines;
  std::vector<std::string> plot_files;  // linked at the end of each family's section if they name the family
};

// report.md: a header (context and the meaning of the columns), then one section per family with one Markdown
// table: N | noise px | outliers | method | success | rot med | rot p90 | trans med | trans p90 | time med (us) |
// cpu med (us) | timeouts | rot/CRB | trans/CRB, one row per (cell, method) in result order. "inf" marks failures (no pose), "-" values
// that were not computed.
std::string FormatMarkdownReport(const SweepConfig& config, const SweepResult& result, const ReportContext& context);

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_MARKDOWN_REPORT_H_
