#include "data_gen/robust_matrix.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "data_gen/synthetic_world.h"
#include "ncsfm/geometry/skew.h"
#include "ncsfm/pose/angular_error.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "ncsfm/util/dense_decompositions.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
// Pushbroom planes at 0.2 to 1.17 rad from perpendicular to the finite slit (|W| >= 0.2), as ncsfm_datagen's
// pushbroom: W = 0 is a true twofold ambiguity (MATH.md §5).
constexpr double kMinPushbroomTilt = 0.2;
constexpr double kMaxPushbroomTilt = 1.17;
// Issue 5's bound on the error of |t| (fraction), before the widening to the CRB.
constexpr double kScaleFraction = 0.1;
// A CRB whose information matrix is this ill-conditioned is not used to widen the tolerances.
constexpr double kMinInformationRatio = 1e-12;

struct FamilyInfo {
  RobustFamily family;
  const char* name;
  CameraClass camera_class;
};

const FamilyInfo kFamilies[] = {
    {RobustFamily::kRig, "rig", CameraClass::kNonCentral},
    {RobustFamily::kAxialBar, "axial_bar", CameraClass::kAxialFinite},
    {RobustFamily::kSphericalMirror, "spherical_mirror", CameraClass::kAxialFinite},
    {RobustFamily::kCentral, "central", CameraClass::kCentralFinite},
    {RobustFamily::kXSlit, "xslit", CameraClass::kXSlitFiniteFinite},
    {RobustFamily::kPushbroom, "pushbroom", CameraClass::kXSlitFiniteInfinite},
    {RobustFamily::kRandomRays, "random_rays", CameraClass::kNonCentral},
    {RobustFamily::kPlanarStereo, "planar_stereo", CameraClass::kAxialFinite},
};

const FamilyInfo& Info(RobustFamily family) {
  for (const FamilyInfo& f : kFamilies) {
    if (f.family == family) return f;
  }
  return kFamilies[0];
}

bool MakeMirrorCase(int n, double outlier_ratio, uint64_t seed, RobustCase* c, std::string* error) {
  WorldOptions options;
  options.family = "spherical_mirror";
  options.num_correspondences = n;
  options.noise_rad = kRobustNoiseRad;
  options.outlier_ratio = outlier_ratio;
  options.max_rotation_deg = kRobustMaxRotationDeg;
  options.random_local_frames = true;
  options.seed = seed;
  SyntheticWorld world;
  const Status s = GenerateWorld(options, &world);
  if (!s.ok()) {
    *error = "spherical_mirror: " + s.message();
    return false;
  }
  c->camera_class = world.camera_class.value();
  c->rays1 = std::move(world.rays1);
  c->rays2 = std::move(world.rays2);
  c->is_outlier = std::move(world.is_outlier);
  c->points1 = std::move(world.points1);
  c->cam2_from_cam1 = world.cam2_from_cam1;
  c->canonical_from_local = world.canonical_from_local;
  return true;
}

// RANSAC's residual of correspondence i under the true pose (twoview/estimate_relative_pose_refined.h).
double TrueResidual(const RobustCase& c, int i) {
  return c.camera_class == CameraClass::kCentralInfinite
             ? UnsignedAngularGap(c.cam2_from_cam1, c.rays1[i], c.rays2[i])
             : AngularError(c.cam2_from_cam1, c.rays1[i], c.rays2[i]);
}

}  // namespace

const std::vector<RobustFamily>& AllRobustFamilies() {
  static const std::vector<RobustFamily> all = [] {
    std::vector<RobustFamily> v;
    for (const FamilyInfo& f : kFamilies) v.push_back(f.family);
    return v;
  }();
  return all;
}

const char* RobustFamilyName(RobustFamily family) { return Info(family).name; }

bool RobustFamilyFromName(const std::string& name, RobustFamily* family) {
  for (const FamilyInfo& f : kFamilies) {
    if (name == f.name) {
      *family = f.family;
      return true;
    }
  }
  return false;
}

uint64_t RobustTrialSeed(RobustFamily family, int num_correspondences, double outlier_ratio, int index) {
  uint64_t h = 0x9E3779B97F4A7C15ULL;
  auto mix = [&h](uint64_t v) {
    h ^= v + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
  };
  mix(static_cast<uint64_t>(family));
  mix(static_cast<uint64_t>(num_correspondences));
  mix(static_cast<uint64_t>(std::llround(outlier_ratio * 1000.0)));
  mix(static_cast<uint64_t>(index));
  return h;
}

bool MakeRobustCase(RobustFamily family, int num_correspondences, double outlier_ratio, uint64_t seed,
                    RobustCase* robust_case, std::string* error) {
  *robust_case = RobustCase();
  if (family == RobustFamily::kSphericalMirror) {
    return MakeMirrorCase(num_correspondences, outlier_ratio, seed, robust_case, error);
  }
  Random rng(seed);
  const CameraClass camera_class = Info(family).camera_class;
  SyntheticCamera camera;
  SyntheticSceneOptions options;
  switch (family) {
    case RobustFamily::kRandomRays:
      camera = SyntheticCamera::Random(CameraClass::kNonCentral, &rng);
      camera.rig_centres.clear();
      break;
    case RobustFamily::kPushbroom: {
      camera = SyntheticCamera::Random(CameraClass::kXSlitFiniteInfinite, &rng);
      const double sign = rng.Uniform() < 0.5 ? -1.0 : 1.0;  // one draw per statement
      camera.pushbroom_theta = 0.5 * M_PI + sign * rng.Uniform(kMinPushbroomTilt, kMaxPushbroomTilt);
      break;
    }
    case RobustFamily::kPlanarStereo: {
      camera = SyntheticCamera::Random(CameraClass::kAxialFinite, &rng);
      const double h = camera.axis_half_length;
      camera.camera_class = CameraClass::kNonCentral;  // two central cameras: axial by geometry
      camera.rig_centres = {Eigen::Vector3d(0, 0, -h), Eigen::Vector3d(0, 0, h)};
      options.planar_scene = true;
      break;
    }
    default:
      camera = SyntheticCamera::Random(camera_class, &rng);
      break;
  }
  options.camera_class = camera.camera_class;
  options.num_correspondences = num_correspondences;
  options.noise_rad = kRobustNoiseRad;
  options.outlier_ratio = outlier_ratio;
  options.max_rotation_rad = kRobustMaxRotationDeg / kRadToDeg;
  options.random_local_frames = true;
  options.seed = rng.engine()();
  SyntheticScene scene = MakeSyntheticScene(options, camera);
  if (static_cast<int>(scene.rays1.size()) != num_correspondences) {
    *error = std::string(Info(family).name) + ": the scene has " + std::to_string(scene.rays1.size()) + " of " +
             std::to_string(num_correspondences) + " correspondences";
    return false;
  }
  robust_case->camera_class = camera_class;
  robust_case->rays1 = std::move(scene.rays1);
  robust_case->rays2 = std::move(scene.rays2);
  robust_case->is_outlier = std::move(scene.is_outlier);
  robust_case->points1 = std::move(scene.points1);
  robust_case->cam2_from_cam1 = scene.cam2_from_cam1;
  robust_case->canonical_from_local = scene.canonical_from_local;
  return true;
}

RobustTolerances RobustTolerancesFor(const RobustCase& c) {
  RobustTolerances tol;
  tol.scale_observable = IsScaleObservable(c.camera_class);
  const Rigid3d& frame = c.canonical_from_local;
  const Rigid3d pose = frame * c.cam2_from_cam1 * frame.Inverse();
  const Eigen::Matrix3d& r = pose.rotation;
  const Eigen::Vector3d& t = pose.translation;
  const double t_norm = t.norm();
  if (!(t_norm > 0.0)) return tol;
  // Pose parameters: a left rotation, then dt (all of it, or only ⟂ t for central cameras).
  const int p = tol.scale_observable ? 6 : 5;
  Eigen::MatrixXd basis_t(3, p - 3);
  if (tol.scale_observable) {
    basis_t.setIdentity();
  } else {
    const Eigen::Vector3d a = t.unitOrthogonal();
    basis_t << a, t.normalized().cross(a);
  }
  // Each inlier: point X (canonical, view 1), observed from each ray's origin with isotropic angular noise;
  // the information of a view on its point is P_perp / range^2. Points marginalised (Schur complement).
  Eigen::MatrixXd information = Eigen::MatrixXd::Zero(p, p);
  for (size_t i = 0; i < c.points1.size(); ++i) {
    if (c.is_outlier[i]) continue;
    const Eigen::Vector3d x = frame * c.points1[i];
    const Eigen::Vector3d rx = r * x;
    const Eigen::Vector3d d1 = x - frame * c.rays1[i].origin;
    const Eigen::Vector3d d2 = rx + t - frame * c.rays2[i].origin;
    const double r1 = d1.norm(), r2 = d2.norm();
    if (!(r1 > 0.0 && r2 > 0.0)) continue;
    const Eigen::Vector3d u1 = d1 / r1, u2 = d2 / r2;
    const Eigen::Matrix3d p1 = (Eigen::Matrix3d::Identity() - u1 * u1.transpose()) / (r1 * r1);
    const Eigen::Matrix3d p2 = (Eigen::Matrix3d::Identity() - u2 * u2.transpose()) / (r2 * r2);
    Eigen::MatrixXd j_pose(3, p);
    j_pose << -Skew(rx), basis_t;
    const Eigen::MatrixXd a = j_pose.transpose() * p2 * j_pose;
    const Eigen::MatrixXd b = j_pose.transpose() * p2 * r;
    const Eigen::Matrix3d cc = p1 + r.transpose() * p2 * r;
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(cc);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12 * cc.trace())) continue;
    information += a - b * ldlt.solve(b.transpose());
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(information);
  const Eigen::VectorXd ev = eig.eigenvalues();
  if (!(ev(p - 1) > 0.0) || ev(0) <= kMinInformationRatio * ev(p - 1)) {
    tol.rotation_crb_deg = tol.direction_crb_deg = tol.scale_crb_fraction = std::numeric_limits<double>::infinity();
    return tol;
  }
  const Eigen::MatrixXd cov = kRobustNoiseRad * kRobustNoiseRad * eig.eigenvectors() *
                              ev.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
  tol.rotation_crb_deg = std::sqrt(cov.topLeftCorner<3, 3>().trace()) * kRadToDeg;
  // dt in canonical coordinates (3 x 3, or 3 x 3 of rank 2 for central cameras).
  const Eigen::Matrix3d cov_t = basis_t * cov.bottomRightCorner(p - 3, p - 3) * basis_t.transpose();
  const Eigen::Vector3d t_hat = t / t_norm;
  const Eigen::Matrix3d perp = Eigen::Matrix3d::Identity() - t_hat * t_hat.transpose();
  tol.direction_crb_deg = std::sqrt((perp * cov_t * perp).trace()) / t_norm * kRadToDeg;
  tol.scale_crb_fraction = tol.scale_observable ? std::sqrt(t_hat.dot(cov_t * t_hat)) / t_norm : 0.0;
  tol.rotation_deg = std::max(tol.rotation_deg, 3.0 * tol.rotation_crb_deg);
  tol.direction_deg = std::max(tol.direction_deg, 3.0 * tol.direction_crb_deg);
  tol.scale_fraction = std::max(kScaleFraction, 3.0 * tol.scale_crb_fraction);
  return tol;
}

RobustTrialResult RunRobustTrial(const RobustCase& c, RefinedRelativePoseOptions options, uint64_t seed) {
  RobustTrialResult out;
  out.tolerances = RobustTolerancesFor(c);
  options.robust.ransac.random_seed = seed;
  RefinedRelativePoseReport report;
  const auto start = std::chrono::steady_clock::now();
  const Status s = EstimateRelativePoseRefined(options, c.rays1, c.rays2, &report);
  out.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!s.ok()) {
    out.message = s.message();
    return out;
  }
  const Rigid3d& frame = c.canonical_from_local;
  const Rigid3d truth = frame * c.cam2_from_cam1 * frame.Inverse();
  const Rigid3d estimate = frame * report.refinement.cam2_from_cam1 * frame.Inverse();
  out.rotation_error_deg = RotationAngleBetween(estimate.rotation, truth.rotation) * kRadToDeg;
  out.direction_error_deg = AngleBetweenVectors(estimate.translation, truth.translation) * kRadToDeg;
  if (out.tolerances.scale_observable) {
    out.scale_error_fraction = std::abs(estimate.translation.norm() / truth.translation.norm() - 1.0);
    out.inverse_scale_error_fraction = std::abs(truth.translation.norm() / estimate.translation.norm() - 1.0);
  }
  // Recall over the true inliers that pass the threshold under the TRUE pose: the noise model rebuilds each ray
  // through a displaced point (the ray stays in its class), which for slit cameras can move the ray's origin
  // along the slit and turn it by more than the threshold; no estimator can call those inliers.
  int inliers = 0, recalled = 0;
  const std::vector<char>& mask = report.refinement.inlier_mask;
  const double threshold = options.robust.ransac.max_error;
  for (size_t i = 0; i < c.is_outlier.size(); ++i) {
    if (c.is_outlier[i]) {
      out.false_inliers += mask[i];
    } else if (TrueResidual(c, static_cast<int>(i)) < threshold) {
      ++inliers;
      recalled += mask[i];
    }
  }
  out.recall = inliers > 0 ? static_cast<double>(recalled) / inliers : 0.0;
  const RobustTolerances& tol = out.tolerances;
  // |t|: within the 10% of issue 5 or, where 3 sigma of the bound is wider, 1/|t| within 3 sigma (RobustTolerances).
  const bool scale_ok = !tol.scale_observable || out.scale_error_fraction < kScaleFraction ||
                        (tol.scale_fraction > kScaleFraction && out.inverse_scale_error_fraction < tol.scale_fraction);
  out.pose_ok = out.rotation_error_deg < tol.rotation_deg && out.direction_error_deg < tol.direction_deg && scale_ok;
  out.success = out.pose_ok && out.recall >= kRobustMinRecall;
  if (!out.pose_ok) {
    out.message = "pose off: rotation " + std::to_string(out.rotation_error_deg) + " deg, direction " +
                  std::to_string(out.direction_error_deg) + " deg, scale " + std::to_string(out.scale_error_fraction) +
                  " (of 1/|t|: " + std::to_string(out.inverse_scale_error_fraction) + ")";
  } else if (!out.success) {
    out.message = "recall " + std::to_string(out.recall);
  }
  return out;
}

}  // namespace ncsfm
