#ifndef NCSFM_BENCH_RUNNER_PROGRESS_H_
#define NCSFM_BENCH_RUNNER_PROGRESS_H_

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace ncsfm {
namespace bench {

// "[##########----------]  50%  120/240 trials  elapsed 0:12  ETA 0:12" (ETA = elapsed / done * remaining;
// "ETA --:--" before the first trial). bar_width = 0 drops the bar.
std::string FormatProgress(int64_t done, int64_t total, double elapsed_s, int bar_width);
// "m:ss", or "h:mm:ss" from one hour on.
std::string FormatDuration(double seconds);

// Progress on a stream (stderr): redrawn in place with '\r' on a terminal, otherwise one plain line every
// plain_interval_s seconds (and at the end), so logs stay readable.
class ProgressReporter {
 public:
  ProgressReporter(std::FILE* stream, bool is_terminal, double plain_interval_s = 10.0);
  void Update(int64_t done, int64_t total);
  // Prints the final state (once) and ends the line.
  void Finish(int64_t done, int64_t total);

 private:
  std::FILE* stream_;
  bool is_terminal_;
  double plain_interval_s_;
  std::chrono::steady_clock::time_point start_;
  double last_plain_s_ = -1e30;
  bool finished_ = false;
};

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_PROGRESS_H_
