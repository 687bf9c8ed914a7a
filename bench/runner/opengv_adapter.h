#ifndef NCSFM_BENCH_RUNNER_OPENGV_ADAPTER_H_
#define NCSFM_BENCH_RUNNER_OPENGV_ADAPTER_H_

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <opengv/relative_pose/NoncentralRelativeAdapter.hpp>
#include <opengv/types.hpp>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {
namespace bench {
namespace internal {

// The rays of a Problem as OpenGV's non-central relative adapter sees them: one "camera" per ray, with
// offset = the ray's origin, rotation = identity and bearing vector = the unit direction, in the view's local
// (OpenGV: "viewpoint") frame. This is exact: OpenGV's ray of correspondence i in viewpoint k is
// offset + s * R_cam * bearing, i.e. our origin + s * direction. Cameras 0..N-1 are view 1's rays, N..2N-1 view 2's.
//
// OpenGV's pose (R12, t12) maps viewpoint 2 into viewpoint 1, X1 = R12 X2 + t12; ncsfm's cam2_from_cam1 is its
// inverse (Rigid3d::FromOpenGV / ToOpenGV).
//
// The adapter refers to vectors owned by this object, which is therefore neither copyable nor movable.
class OpenGVRays {
 public:
  OpenGVRays(const std::vector<Ray>& rays1, const std::vector<Ray>& rays2);
  OpenGVRays(const OpenGVRays&) = delete;
  OpenGVRays& operator=(const OpenGVRays&) = delete;

  opengv::relative_pose::NoncentralRelativeAdapter& adapter() { return *adapter_; }
  int size() const { return static_cast<int>(bearings1_.size()); }
  // Sets the adapter's pose (used by OpenGV as the start of optimize_nonlinear) from cam2_from_cam1.
  void SetPose(const Rigid3d& cam2_from_cam1);

 private:
  opengv::bearingVectors_t bearings1_, bearings2_;
  std::vector<int> cameras1_, cameras2_;
  opengv::translations_t offsets_;
  opengv::rotations_t rotations_;
  std::unique_ptr<opengv::relative_pose::NoncentralRelativeAdapter> adapter_;
};

// cam2_from_cam1 from an OpenGV transformation [R12 | t12]. False if it is not finite.
bool PoseFromOpenGV(const opengv::transformation_t& transformation, Rigid3d* cam2_from_cam1);

// Translation t12 (OpenGV's convention) given the rotation R12, by linear least squares on the generalised
// epipolar constraint of all correspondences: (f1 x R12 f2) . (t12 + R12 o2 - o1) = 0 for rays (o1, f1) in
// viewpoint 1 and (o2, f2) in viewpoint 2. This is the step OpenGV's SIXPT sample-consensus problem applies
// to its sample (as a 4x4 eigenproblem); here it is solved inhomogeneously. Returns false if the 3x3 normal
// equations are singular. On central data (one centre o) a zero baseline, R12 o + t12 = o, satisfies every
// constraint exactly: without noise the true t12 is a second solution (singular: false), with noise the
// least-squares answer is the zero baseline. These non-central methods cannot recover a central camera's
// translation.
bool TranslationGivenRotation(const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                              const Eigen::Matrix3d& r12, Eigen::Vector3d* t12);

}  // namespace internal
}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_OPENGV_ADAPTER_H_
