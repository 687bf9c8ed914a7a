#include "bench/runner/timed_call.h"

#include <chrono>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

namespace ncsfm {
namespace bench {
namespace {

using Clock = std::chrono::steady_clock;

// Busy for a fixed wall time: spinning (uses CPU, checks the CPU budget unless told to ignore it) or sleeping
// (uses no CPU).
class BusyMethod : public Method {
 public:
  BusyMethod(int duration_ms, bool spin, bool cooperative = true)
      : duration_ms_(duration_ms), spin_(spin), cooperative_(cooperative) {}
  std::string name() const override { return "busy"; }
  bool Solve(const Problem& problem, MethodOutput* output) const override {
    const CpuBudget budget(problem.options.cpu_time_limit_us);
    const Clock::time_point end = Clock::now() + std::chrono::milliseconds(duration_ms_);
    volatile double sink = 0.0;
    while (Clock::now() < end) {
      if (spin_) {
        if (cooperative_ && budget.Exceeded()) {
          output->timed_out = true;
          return false;
        }
        for (int i = 0; i < 1000; ++i) sink = sink + std::sqrt(static_cast<double>(i));
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    output->cam2_from_cam1.push_back(Rigid3d::Identity());
    return true;
  }

 private:
  int duration_ms_;
  bool spin_;
  bool cooperative_;
};

TEST(TimedCall, WithoutLimitRunsToCompletion) {
  MethodOutput output;
  EXPECT_TRUE(RunWithTimeLimit(std::make_shared<BusyMethod>(5, false), Problem(), 0.0, &output));
  EXPECT_EQ(output.cam2_from_cam1.size(), 1u);
  EXPECT_GE(output.time_us, 5000.0);
  EXPECT_GE(output.cpu_time_us, 0.0);
  EXPECT_LT(output.cpu_time_us, output.time_us);  // sleeping costs no CPU
}

TEST(TimedCall, WithinTheLimitReturnsTheResult) {
  MethodOutput output;
  EXPECT_TRUE(RunWithTimeLimit(std::make_shared<BusyMethod>(5, true), Problem(), 1000.0, &output));
  EXPECT_FALSE(output.timed_out);
  EXPECT_EQ(output.cam2_from_cam1.size(), 1u);
}

TEST(TimedCall, CooperativeMethodStopsAtTheCpuTimeLimit) {
  MethodOutput output;
  EXPECT_FALSE(RunWithTimeLimit(std::make_shared<BusyMethod>(5000, true), Problem(), 20.0, &output));
  EXPECT_TRUE(output.timed_out);
  EXPECT_GE(output.cpu_time_us, 20000.0);
  EXPECT_LT(output.time_us, 1e6);
  EXPECT_EQ(NumRunningAbandonedCalls(), 0);
}

TEST(TimedCall, MethodIgnoringTheLimitIsAbandonedByCpuTime) {
  MethodOutput output;
  // Spins for 1.5 s without looking at its budget: abandoned once it used 2 x 20 + 50 ms of CPU.
  EXPECT_FALSE(RunWithTimeLimit(std::make_shared<BusyMethod>(1500, true, false), Problem(), 20.0, &output));
  EXPECT_TRUE(output.timed_out);
  EXPECT_TRUE(output.cam2_from_cam1.empty());
  EXPECT_TRUE(std::isnan(output.cpu_time_us));
  EXPECT_GE(output.time_us, 1000.0 * (kCpuTimeFactor * 20.0 + kCpuTimeMarginMs));
  EXPECT_LT(output.time_us, 1.4e6);
  EXPECT_EQ(NumRunningAbandonedCalls(), 1);
  EXPECT_TRUE(WaitForAbandonedCalls(10000.0));
  EXPECT_EQ(NumRunningAbandonedCalls(), 0);
}

}  // namespace
}  // namespace bench
}  // namespace ncsfm
