#ifndef NCSFM_BENCH_RUNNER_METHOD_H_
#define NCSFM_BENCH_RUNNER_METHOD_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/classify/canonical_frame.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {
namespace bench {

// Settings the runner hands to every method of a trial. They come from flags, never from the ground truth.
struct MethodOptions {
  // Inlier threshold of robust methods: angular error of a ray, in radians. Methods convert it to their own
  // units (OpenGV: see opengv_methods.h).
  double inlier_threshold_rad = 2.5e-3;
  int ransac_max_iterations = 1000;
  double ransac_confidence = 0.99;
  // Seed of any random component of the method. Derived from the trial seed and the method name, so it does
  // not depend on the thread count, the order of the trials or the other methods selected.
  uint64_t seed = 0;
  // Cooperative time limit in CPU time of the thread running Solve (a loaded machine then does not change the
  // results). A method that can stop early should check a CpuBudget made from it at the start of Solve, give
  // up once it is exceeded, set MethodOutput::timed_out and return false. <= 0: no limit. The runner also
  // abandons calls that overrun in wall-clock time (timed_call.h).
  double cpu_time_limit_us = 0.0;
};

// CPU time consumed by the calling thread, in microseconds (CLOCK_THREAD_CPUTIME_ID).
double ThreadCpuTimeUs();

// A CPU-time budget of the calling thread, counted from construction.
class CpuBudget {
 public:
  explicit CpuBudget(double limit_us) : start_us_(ThreadCpuTimeUs()), limit_us_(limit_us) {}
  // True once more than limit_us of CPU time was used (never for limit_us <= 0).
  bool Exceeded() const { return limit_us_ > 0.0 && ThreadCpuTimeUs() - start_us_ > limit_us_; }

 private:
  double start_us_;
  double limit_us_;
};

// One two-view relative-pose problem, identical for every method of a trial.
struct Problem {
  // Corresponding rays in the local frames of view 1 and view 2 (rays1[i] <-> rays2[i]); unit directions;
  // the origin is where the light reaches the camera (shared/RAYFILE.md).
  std::vector<Ray> rays1, rays2;
  // The class of the camera (the same camera in both views) and its calibrated class geometry: the canonical
  // frame of MATH.md §6 in the camera's local frame, with the x-slit parameters W, Y. A method may use it the
  // way a calibrated system would; it carries no information about the pose.
  CameraClass camera_class = CameraClass::kNonCentral;
  CanonicalFrame frame;
  MethodOptions options;
};

// What a method returns: pose hypotheses, best first if the method ranks them. The runner scores the
// candidate closest to the ground truth (PoseLib's convention for solvers with several solutions), so a
// method should return only candidates it considers valid.
struct MethodOutput {
  // Each candidate maps view 1's local frame into view 2's: X2 = R X1 + t (shared/RAYFILE.md).
  std::vector<Rigid3d> cam2_from_cam1;
  int num_iterations = 0;     // RANSAC iterations, 0 for non-iterative methods
  int num_inliers = -1;       // -1 if the method does not classify inliers
  bool timed_out = false;     // the method gave up at options.cpu_time_limit_us
  std::string message;        // why Solve failed, for logs
  // Wall time and CPU time (of the thread running Solve) in microseconds, measured by the runner
  // (timed_call.h), not by the method. The CPU time does not count waiting for a core on a loaded machine.
  double time_us = 0.0;
  double cpu_time_us = 0.0;
};

// A relative-pose method under test (PoseLib's benchmark harness, STYLE.md §8). Implementations must be
// stateless (Solve is const and may run concurrently on several threads) and never throw.
class Method {
 public:
  virtual ~Method() = default;
  // Unique name used by --methods, in the CSV and in plots, e.g. "opengv_17pt".
  virtual std::string name() const = 0;
  // Solves `problem`. Returns false (with output->message set) if the method produced no pose; that counts as
  // a failure of the trial. A true return must come with at least one candidate.
  virtual bool Solve(const Problem& problem, MethodOutput* output) const = 0;
};

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_METHOD_H_
