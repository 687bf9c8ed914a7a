#include "bench/runner/method.h"

#include <time.h>

namespace ncsfm {
namespace bench {

double ThreadCpuTimeUs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

}  // namespace bench
}  // namespace ncsfm
