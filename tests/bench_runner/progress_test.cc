#include "bench/runner/progress.h"

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace ncsfm {
namespace bench {
namespace {

TEST(Progress, Durations) {
  EXPECT_EQ(FormatDuration(0.0), "0:00");
  EXPECT_EQ(FormatDuration(75.4), "1:15");
  EXPECT_EQ(FormatDuration(3725.0), "1:02:05");
  EXPECT_EQ(FormatDuration(-3.0), "0:00");
}

TEST(Progress, BarPercentAndEta) {
  // 30 of 120 done in 10 s: 90 left at 3 per second -> 30 s.
  EXPECT_EQ(FormatProgress(30, 120, 10.0, 8), "[##------]  25%  30/120 trials  elapsed 0:10  ETA 0:30");
  EXPECT_EQ(FormatProgress(0, 120, 1.0, 0), "  0%  0/120 trials  elapsed 0:01  ETA --:--");
  EXPECT_EQ(FormatProgress(120, 120, 61.0, 4), "[####] 100%  120/120 trials  elapsed 1:01  ETA 0:00");
}

TEST(Progress, PlainLinesWhenNotATerminal) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  ProgressReporter reporter(file, /*is_terminal=*/false, /*plain_interval_s=*/3600.0);
  reporter.Update(1, 4);  // first update prints
  reporter.Update(2, 4);  // within the interval: silent
  reporter.Finish(4, 4);
  reporter.Finish(4, 4);  // once only
  std::rewind(file);
  std::string text;
  for (int c = std::fgetc(file); c != EOF; c = std::fgetc(file)) text += static_cast<char>(c);
  std::fclose(file);
  EXPECT_EQ(text.find('\r'), std::string::npos);
  int lines = 0;
  for (char c : text) lines += c == '\n' ? 1 : 0;
  EXPECT_EQ(lines, 2) << text;
  EXPECT_NE(text.find(" 25%  1/4 trials"), std::string::npos);
  EXPECT_NE(text.find("100%  4/4 trials"), std::string::npos);
}

}  // namespace
}  // namespace bench
}  // namespace ncsfm
