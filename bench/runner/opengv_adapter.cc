#include "bench/runner/opengv_adapter.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace bench {
namespace internal {

OpenGVRays::OpenGVRays(const std::vector<Ray>& rays1, const std::vector<Ray>& rays2) {
  const size_t n = std::min(rays1.size(), rays2.size());
  bearings1_.reserve(n);
  bearings2_.reserve(n);
  offsets_.reserve(2 * n);
  for (size_t i = 0; i < n; ++i) {
    bearings1_.push_back(rays1[i].direction.normalized());
    bearings2_.push_back(rays2[i].direction.normalized());
    cameras1_.push_back(static_cast<int>(i));
    cameras2_.push_back(static_cast<int>(n + i));
  }
  for (size_t i = 0; i < n; ++i) offsets_.push_back(rays1[i].origin);
  for (size_t i = 0; i < n; ++i) offsets_.push_back(rays2[i].origin);
  rotations_.assign(2 * n, Eigen::Matrix3d::Identity());
  adapter_ = std::make_unique<opengv::relative_pose::NoncentralRelativeAdapter>(
      bearings1_, bearings2_, cameras1_, cameras2_, offsets_, rotations_);
}

void OpenGVRays::SetPose(const Rigid3d& cam2_from_cam1) {
  const Rigid3d opengv_pose = cam2_from_cam1.ToOpenGV();
  adapter_->setR12(opengv_pose.rotation);
  adapter_->sett12(opengv_pose.translation);
}

bool PoseFromOpenGV(const opengv::transformation_t& transformation, Rigid3d* cam2_from_cam1) {
  if (!transformation.allFinite()) return false;
  const Eigen::Matrix3d r12 = transformation.leftCols<3>();
  const Eigen::Vector3d t12 = transformation.col(3);
  *cam2_from_cam1 = Rigid3d::FromOpenGV(r12, t12);
  return true;
}

bool TranslationGivenRotation(const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                              const Eigen::Matrix3d& r12, Eigen::Vector3d* t12) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  const size_t n = std::min(rays1.size(), rays2.size());
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d f1 = rays1[i].direction.normalized();
    const Eigen::Vector3d f2 = r12 * rays2[i].direction.normalized();
    const Eigen::Vector3d c = f1.cross(f2);
    const double d = c.dot(r12 * rays2[i].origin - rays1[i].origin);
    ata += c * c.transpose();
    atb -= d * c;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(ata);
  const Eigen::Vector3d ev = eig.eigenvalues();
  // Relative conditioning: the smallest eigenvalue carries the information about the least-constrained
  // direction; below this ratio that direction is not determined by the data.
  constexpr double kMinEigenvalueRatio = 1e-12;
  if (!(ev(2) > 0.0) || ev(0) <= kMinEigenvalueRatio * ev(2)) return false;
  *t12 = eig.eigenvectors() * (eig.eigenvectors().transpose() * atb).cwiseQuotient(ev);
  return t12->allFinite();
}

}  // namespace internal
}  // namespace bench
}  // namespace ncsfm
