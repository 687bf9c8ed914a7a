#ifndef NCSFM_BENCH_RUNNER_TIMED_CALL_H_
#define NCSFM_BENCH_RUNNER_TIMED_CALL_H_

#include <memory>

#include "bench/runner/method.h"

namespace ncsfm {
namespace bench {

// Runs method->Solve(problem) under a time limit and fills *output, including output->time_us and
// output->cpu_time_us (wall and thread CPU time of Solve, measured on the thread that runs it). Returns Solve's
// result, or false on a timeout.
//
// time_limit_ms <= 0: no limit; Solve runs on the calling thread.
// time_limit_ms > 0: problem.options.cpu_time_limit_us is set to the limit, in CPU time of the solving thread
// (methods that can stop early, such as the OpenGV RANSAC methods, stop there and report timed_out; CPU time
// keeps the outcome independent of the machine's load). Solve runs on a fresh thread that owns a copy of the
// problem and shares ownership of the method. A watchdog on the calling thread abandons the call once the
// worker has used kCpuTimeFactor x limit + kCpuTimeMarginMs of CPU time (it ignores the cooperative limit) or,
// for a worker that blocks instead of computing, after max(kMinWallClockLimitMs, kWallClockFactor x limit) of
// wall clock. Both are generous, so that a cooperative method always stops first, whatever the machine's load.
// An abandoned thread is detached and keeps running on its own copies (it cannot corrupt any result, since
// nothing it writes is read again); the call counts as a timed-out failure with time_us = the time waited and
// cpu_time_us = NaN. Abandoned threads still compete for
// the CPU until they finish, which slows later calls; the OpenGV methods' cooperative stop makes this rare.
inline constexpr double kCpuTimeFactor = 2.0;
inline constexpr double kCpuTimeMarginMs = 50.0;
inline constexpr double kWallClockFactor = 50.0;
inline constexpr double kMinWallClockLimitMs = 30000.0;

bool RunWithTimeLimit(const std::shared_ptr<const Method>& method, const Problem& problem, double time_limit_ms,
                      MethodOutput* output);

// Number of abandoned calls whose thread is still running.
int NumRunningAbandonedCalls();
// Waits up to timeout_ms for all abandoned calls to finish; returns true if none is left running.
bool WaitForAbandonedCalls(double timeout_ms);

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_TIMED_CALL_H_
