#include "bench/runner/timed_call.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <thread>

#include <pthread.h>
#include <time.h>

namespace ncsfm {
namespace bench {
namespace {

using Clock = std::chrono::steady_clock;

// How often the watchdog looks at the worker's CPU time.
constexpr int kPollIntervalMs = 5;

double MicrosecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

// Solve with wall and CPU timing.
bool TimedSolve(const Method& method, const Problem& problem, MethodOutput* output) {
  const Clock::time_point start = Clock::now();
  const double cpu_start = ThreadCpuTimeUs();
  const bool solved = method.Solve(problem, output);
  output->cpu_time_us = ThreadCpuTimeUs() - cpu_start;
  output->time_us = MicrosecondsSince(start);
  return solved;
}

// Abandoned calls still running: guarded by AbandonedMutex(), waited on with AbandonedDone().
std::mutex& AbandonedMutex() {
  static std::mutex* mutex = new std::mutex;
  return *mutex;
}
std::condition_variable& AbandonedDone() {
  static std::condition_variable* cv = new std::condition_variable;
  return *cv;
}
int& AbandonedCount() {
  static int count = 0;
  return count;
}

struct CallState {
  explicit CallState(const Problem& p) : problem(p) {}
  Problem problem;
  MethodOutput output;
  bool solved = false;
  bool done = false;
  bool abandoned = false;
  std::mutex mutex;
  std::condition_variable cv;
};

}  // namespace

bool RunWithTimeLimit(const std::shared_ptr<const Method>& method, const Problem& problem, double time_limit_ms,
                      MethodOutput* output) {
  *output = MethodOutput();
  if (!(time_limit_ms > 0.0)) {
    return TimedSolve(*method, problem, output);
  }

  const Clock::time_point start = Clock::now();
  const Clock::time_point wall_deadline =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(
                  std::max(kMinWallClockLimitMs, kWallClockFactor * time_limit_ms)));
  const double cpu_limit_us = 1000.0 * (kCpuTimeFactor * time_limit_ms + kCpuTimeMarginMs);
  auto state = std::make_shared<CallState>(problem);
  state->problem.options.cpu_time_limit_us = 1000.0 * time_limit_ms;

  std::thread worker([state, method] {
    MethodOutput local;
    const bool solved = TimedSolve(*method, state->problem, &local);
    bool abandoned;
    {
      std::lock_guard<std::mutex> lock(state->mutex);
      state->output = std::move(local);
      state->solved = solved;
      state->done = true;
      abandoned = state->abandoned;
    }
    state->cv.notify_all();
    if (abandoned) {
      std::lock_guard<std::mutex> lock(AbandonedMutex());
      --AbandonedCount();
      AbandonedDone().notify_all();
    }
  });

  clockid_t worker_clock;
  const bool has_worker_clock = pthread_getcpuclockid(worker.native_handle(), &worker_clock) == 0;
  auto worker_cpu_us = [&]() -> double {
    timespec ts;
    if (!has_worker_clock || clock_gettime(worker_clock, &ts) != 0) return 0.0;
    return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
  };

  std::unique_lock<std::mutex> lock(state->mutex);
  while (!state->cv.wait_for(lock, std::chrono::milliseconds(kPollIntervalMs), [&] { return state->done; })) {
    if (worker_cpu_us() > cpu_limit_us || Clock::now() > wall_deadline) break;
  }
  if (state->done) {
    lock.unlock();
    worker.join();
    *output = std::move(state->output);
    return state->solved;
  }
  state->abandoned = true;
  {
    std::lock_guard<std::mutex> count_lock(AbandonedMutex());
    ++AbandonedCount();
  }
  lock.unlock();
  worker.detach();
  output->timed_out = true;
  output->message = "abandoned at the time limit";
  output->time_us = MicrosecondsSince(start);
  output->cpu_time_us = std::numeric_limits<double>::quiet_NaN();  // the thread is still running
  return false;
}

int NumRunningAbandonedCalls() {
  std::lock_guard<std::mutex> lock(AbandonedMutex());
  return AbandonedCount();
}

bool WaitForAbandonedCalls(double timeout_ms) {
  std::unique_lock<std::mutex> lock(AbandonedMutex());
  return AbandonedDone().wait_for(lock, std::chrono::duration<double, std::milli>(timeout_ms),
                                  [] { return AbandonedCount() == 0; });
}

}  // namespace bench
}  // namespace ncsfm
