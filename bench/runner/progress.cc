#include "bench/runner/progress.h"

#include <algorithm>
#include <cmath>

namespace ncsfm {
namespace bench {

std::string FormatDuration(double seconds) {
  const long total = std::max(0L, std::lround(seconds));
  char buffer[32];
  if (total >= 3600) {
    std::snprintf(buffer, sizeof(buffer), "%ld:%02ld:%02ld", total / 3600, (total / 60) % 60, total % 60);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%ld:%02ld", total / 60, total % 60);
  }
  return buffer;
}

std::string FormatProgress(int64_t done, int64_t total, double elapsed_s, int bar_width) {
  const double fraction = total > 0 ? std::clamp(static_cast<double>(done) / static_cast<double>(total), 0.0, 1.0) : 1.0;
  std::string line;
  if (bar_width > 0) {
    const int filled = static_cast<int>(std::floor(fraction * bar_width));
    line = "[" + std::string(filled, '#') + std::string(bar_width - filled, '-') + "] ";
  }
  char buffer[128];
  std::snprintf(buffer, sizeof(buffer), "%3.0f%%  %lld/%lld trials  elapsed %s  ETA ", 100.0 * fraction,
                static_cast<long long>(done), static_cast<long long>(total), FormatDuration(elapsed_s).c_str());
  line += buffer;
  if (done > 0) {
    line += FormatDuration(elapsed_s / static_cast<double>(done) * static_cast<double>(std::max<int64_t>(0, total - done)));
  } else {
    line += "--:--";
  }
  return line;
}

ProgressReporter::ProgressReporter(std::FILE* stream, bool is_terminal, double plain_interval_s)
    : stream_(stream),
      is_terminal_(is_terminal),
      plain_interval_s_(plain_interval_s),
      start_(std::chrono::steady_clock::now()) {}

void ProgressReporter::Update(int64_t done, int64_t total) {
  if (finished_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (is_terminal_) {
    std::fprintf(stream_, "\r%s\033[K", FormatProgress(done, total, elapsed, 30).c_str());
    std::fflush(stream_);
  } else if (elapsed - last_plain_s_ >= plain_interval_s_) {
    last_plain_s_ = elapsed;
    std::fprintf(stream_, "%s\n", FormatProgress(done, total, elapsed, 0).c_str());
    std::fflush(stream_);
  }
}

void ProgressReporter::Finish(int64_t done, int64_t total) {
  if (finished_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stream_, is_terminal_ ? "\r%s\033[K\n" : "%s\n",
               FormatProgress(done, total, elapsed, is_terminal_ ? 30 : 0).c_str());
  std::fflush(stream_);
  finished_ = true;
}

}  // namespace bench
}  // namespace ncsfm
