#include "ncsfm/ransac/relative_pose_estimator.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include <Eigen/Geometry>

#include "ncsfm/pose/angular_error.h"
#include "ncsfm/pose/axis_shift.h"
#include "ncsfm/pose/cheirality.h"
#include "ncsfm/solvers/central_relative_pose_5pt.h"
#include "ncsfm/solvers/generalized_relative_pose_6pt.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

// Two rays closer than this (origin and unit direction) are the same ray; ray origins closer than this
// (relative to the camera extent) are one origin.
constexpr double kSameRayTol = 1e-12;

MinimalSolver Supported(CameraClass camera_class, MinimalSolver solver) {
  if (solver == MinimalSolver::kCentral5pt && camera_class != CameraClass::kCentralFinite) return MinimalSolver::kLinear;
  if (solver == MinimalSolver::kGeneralized6pt &&
      (camera_class == CameraClass::kCentralFinite || camera_class == CameraClass::kCentralInfinite)) {
    return MinimalSolver::kLinear;
  }
  return solver;
}

bool SameRay(const Ray& a, const Ray& b) {
  const double scale = 1.0 + a.origin.norm();
  return (a.origin - b.origin).norm() <= kSameRayTol * scale &&
         (a.direction.normalized() - b.direction.normalized()).norm() <= kSameRayTol;
}

// Six-point solver settings (measured, see the header): for minimal samples a few cheap starts, since
// RANSAC makes up for a missed root with more samples; for non-minimal fits the full start set.
// Minimal samples stop after 10 Levenberg-Marquardt iterations (was 15): most descents converge in 6-10, and a
// /tmp trace of pushbroom starts on 768 clean samples (random start rotations) found the true root from 4.9%
// of them at 10 iterations (9.1 per descent on average) against 5.2% at 15 (10.9) and 5.4% at 40 (15.8).
// Robust-matrix problems (N = 100, 50%, 200 trials per family; 30%, 300 for pushbroom and planar stereo): the
// same failing trials on all 8 families; at N = 1000 50% planar stereo lost trial 53 of the matrix's 100 (98 ->
// 97) and kept 196 of the fresh trials 100-299; callgrind, 10 trials N = 100 50%: pushbroom -8.5%, rig -5%.
GeneralizedRelativePose6ptOptions SixPointOptions(bool minimal) {
  GeneralizedRelativePose6ptOptions six;
  if (!minimal) {
    six.num_start_sets = 1;
    return six;
  }
  six.max_iterations = 10;
  six.num_start_sets = 0;
  return six;
}

// Axial-infinite and x-slit-finite-infinite directions are confined to planes, so the direction-aligning
// rotation keeps those planes fixed (R e1 = e1 for axial-infinite: the degenerate pose of MATH.md §5) and
// its descent reached the truth in 0 of 1,600 clean samples. Their minimal samples descend instead from
// this many starts, spread as far apart as rotations go (the Klein four-group {I, Rx(pi), Ry(pi), Rz(pi)}:
// 180 deg between any two) and turned by a rotation drawn uniformly for each sample.
int NumSpreadStarts(CameraClass camera_class) {
  switch (camera_class) {
    case CameraClass::kAxialInfinite: return 2;
    case CameraClass::kXSlitFiniteInfinite: return 3;
    default: return 0;
  }
}

// SplitMix64's finaliser (Steele, Lea, Flood 2014): a well-mixed 64-bit hash step.
uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// The starts of a minimal sample (see NumSpreadStarts): Q * K_j, j < count, with Q uniform on SO(3)
// (Shoemake's quaternion from three uniforms) drawn from a hash of the sample's indices, so that the same
// sample always gets the same starts and the run stays deterministic for a given RANSAC seed.
std::vector<Eigen::Matrix3d> SpreadStarts(const std::vector<int>& sample, int count) {
  uint64_t h = 0x9e3779b97f4a7c15ull;
  for (int i : sample) h = SplitMix64(h ^ static_cast<uint64_t>(i));
  double u[3];
  for (double& x : u) {
    h = SplitMix64(h);
    x = UnitIntervalFromBits(h);
  }
  const Eigen::Matrix3d rotation = ShoemakeQuaternion(u[0], u[1], u[2]).toRotationMatrix();
  std::vector<Eigen::Matrix3d> starts;
  for (int j = 0; j < count && j < 4; ++j) {
    Eigen::Vector3d signs = -Eigen::Vector3d::Ones();  // j = 1, 2, 3: rotation by pi about axis j - 1
    if (j == 0) signs.setOnes();
    else signs(j - 1) = 1.0;
    starts.push_back(rotation * signs.asDiagonal());
  }
  return starts;
}

}  // namespace

MinimalSolver DefaultMinimalSolver(CameraClass camera_class) {
  switch (camera_class) {
    case CameraClass::kCentralFinite: return MinimalSolver::kCentral5pt;
    case CameraClass::kCentralInfinite: return MinimalSolver::kLinear;
    default: return MinimalSolver::kGeneralized6pt;
  }
}

int MinimalSampleSize(CameraClass camera_class, MinimalSolver solver) {
  switch (Supported(camera_class, solver)) {
    case MinimalSolver::kCentral5pt: return 5;
    case MinimalSolver::kGeneralized6pt: return 6;
    case MinimalSolver::kLinear: break;
  }
  return MinimalCorrespondences(camera_class);
}

RelativePoseEstimator::RelativePoseEstimator(CameraClass camera_class, const LinearRelativePoseOptions& options,
                                             const CanonicalFrame& frame1, const CanonicalFrame& frame2,
                                             std::vector<Ray> rays1, std::vector<Ray> rays2)
    : RelativePoseEstimator(camera_class, options, frame1, frame2, std::move(rays1), std::move(rays2),
                            DefaultMinimalSolver(camera_class)) {}

RelativePoseEstimator::RelativePoseEstimator(CameraClass camera_class, const LinearRelativePoseOptions& options,
                                             const CanonicalFrame& frame1, const CanonicalFrame& frame2,
                                             std::vector<Ray> rays1, std::vector<Ray> rays2, MinimalSolver solver)
    : kMinNumSamples(MinimalSampleSize(camera_class, solver)),
      camera_class_(camera_class),
      solver_(Supported(camera_class, solver)),
      options_(options),
      frame1_(frame1),
      frame2_(frame2),
      rays1_(std::move(rays1)),
      rays2_(std::move(rays2)) {
  lines1_.reserve(rays1_.size());
  lines2_.reserve(rays2_.size());
  for (const Ray& r : rays1_) lines1_.push_back(r.ToPlucker().Normalized());
  for (const Ray& r : rays2_) lines2_.push_back(r.ToPlucker().Normalized());
  if (IsScaleObservable(camera_class_) && !rays1_.empty()) {
    double sum_sq = 0.0;
    for (const std::vector<Ray>* rays : {&rays1_, &rays2_}) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const Ray& r : *rays) mean += r.origin;
      mean /= static_cast<double>(rays->size());
      for (const Ray& r : *rays) sum_sq += (r.origin - mean).squaredNorm();
    }
    extent_ = std::sqrt(sum_sq / (2.0 * rays1_.size()));
    if (extent_ > 0.0) max_baseline_ = kMaxBaselineToCameraExtent * extent_;
  }
  if (camera_class_ == CameraClass::kXSlitFiniteInfinite && rays1_.size() > 1) {
    plane_normal1_ = XSlitInfinitePlaneNormalCanonical(frame1_);
    plane_normal2_ = XSlitInfinitePlaneNormalCanonical(frame2_);
    // Fixed pairs of different correspondences: i spread evenly over the data, j = i + an offset in [1, n - 1]
    // that changes with k (so never i itself).
    const int n = static_cast<int>(rays1_.size());
    const int num = std::min(kNumShuffledPairs, n);
    for (int k = 0; k < num; ++k) {
      const int i = static_cast<int>((static_cast<long>(k) * n) / num);
      const int j = (i + 1 + (7 * k + 3) % (n - 1)) % n;
      shuffled_pairs_.emplace_back(i, j);
    }
  }
}

bool RelativePoseEstimator::IsModelDegenerate(const Model& model) const {
  if (degeneracy_threshold_ <= 0.0 || shuffled_pairs_.empty()) return false;
  const double c = std::abs((model.rotation * plane_normal1_).dot(plane_normal2_));
  if (c < std::cos(kCoincidentPlanesGateRad)) return false;
  const int num = static_cast<int>(shuffled_pairs_.size());
  const int max_explained = 2 + num / 100;
  int explained = 0;
  for (const auto& [i, j] : shuffled_pairs_) {
    const double r = AngularError(model, rays1_[i], rays2_[j]);
    if (std::isfinite(r) && r < degeneracy_threshold_ && ++explained > max_explained) return true;
  }
  return false;
}

bool RelativePoseEstimator::IsSampleDegenerate(const std::vector<int>& sample) const {
  for (size_t i = 0; i < sample.size(); ++i) {
    for (size_t j = i + 1; j < sample.size(); ++j) {
      if (SameRay(rays1_[sample[i]], rays1_[sample[j]]) && SameRay(rays2_[sample[i]], rays2_[sample[j]])) return true;
    }
  }
  if (solver_ != MinimalSolver::kGeneralized6pt || sample.empty()) return false;
  for (const std::vector<Ray>* rays : {&rays1_, &rays2_}) {
    const Eigen::Vector3d& o = (*rays)[sample[0]].origin;
    bool one_origin = true;
    for (int i : sample) one_origin = one_origin && ((*rays)[i].origin - o).norm() <= kSameRayTol * (1.0 + o.norm());
    if (one_origin) return true;
  }
  return false;
}

int RelativePoseEstimator::SelectCandidates(const std::vector<int>& sample,
                                            std::vector<RelativePoseCandidate>* candidates,
                                            std::vector<Model>* models) const {
  std::vector<Ray> r1, r2;
  r1.reserve(sample.size());
  r2.reserve(sample.size());
  for (int i : sample) {
    r1.push_back(rays1_[i]);
    r2.push_back(rays2_[i]);
  }
  if (camera_class_ == CameraClass::kAxialFinite) ResolveAxisShift(candidates);
  CheiralityOptions cheirality;
  cheirality.max_tested = 0;
  EvaluateCheirality(r1, r2, cheirality, candidates);
  RankCandidates(CandidateRankingOptions(), candidates);
  if (candidates->empty()) return 0;
  // Keep every candidate as good as the best on cheirality (ties: e.g. the W = 0 pushbroom's twofold
  // ambiguity on a sample where it cannot be resolved, or several six-point roots).
  const RelativePoseCandidate& best = candidates->front();
  for (const RelativePoseCandidate& c : *candidates) {
    if (static_cast<long>(c.num_in_front) * best.num_tested < static_cast<long>(best.num_in_front) * c.num_tested) break;
    if (max_baseline_ > 0.0 && !(c.cam2_from_cam1.translation.norm() <= max_baseline_)) continue;
    if (IsModelDegenerate(c.cam2_from_cam1)) continue;
    models->push_back(c.cam2_from_cam1);
  }
  return static_cast<int>(models->size());
}

void RelativePoseEstimator::ResolveAxisShift(std::vector<RelativePoseCandidate>* candidates) const {
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // canonical axial frames
  const size_t num = candidates->size();
  for (size_t k = 0; k < num; ++k) {
    RelativePoseCandidate& c = (*candidates)[k];
    const bool flagged = (c.unobservable & kTranslationAlongAxis) != 0;
    if (!flagged && !AxesCoincideCanonical(c.cam2_from_cam1, kCoincidentAxesAngleTol, kCoincidentAxesOffsetTol * extent_)) {
      continue;
    }
    AxisShiftChoice choice;
    if (!ChooseShiftAlongAxis(c.cam2_from_cam1, axis, rays1_, rays2_, nullptr, &choice) || choice.shift == 0.0) continue;
    if (flagged) {
      c.cam2_from_cam1.translation += choice.shift * axis;
    } else {
      // Nearly coincident: the shift is observable but weakly, so keep the hypothesis and add the shifted one.
      RelativePoseCandidate shifted = c;
      shifted.cam2_from_cam1.translation += choice.shift * axis;
      candidates->push_back(shifted);
    }
  }
}

int RelativePoseEstimator::EstimateLinear(const std::vector<int>& sample, const LinearRelativePoseOptions& options,
                                          std::vector<Model>* models) const {
  std::vector<PluckerLine> l1, l2;
  l1.reserve(sample.size());
  l2.reserve(sample.size());
  for (int i : sample) {
    l1.push_back(lines1_[i]);
    l2.push_back(lines2_[i]);
  }
  ReducedEssential essential;
  std::vector<RelativePoseCandidate> candidates;
  if (!LinearRelativePoseInCanonicalFrames(camera_class_, options, l1, l2, frame1_, frame2_, &essential,
                                           &candidates)
           .ok()) {
    return 0;
  }
  return SelectCandidates(sample, &candidates, models);
}

// The five- or six-point solver on the sample (minimal, current == nullptr: the direction-aligning start
// alone for the six points, or the spread starts of SpreadStarts; non-minimal: the six-point least squares
// from the current model's rotation, or for axial-finite from the direction-aligning start and one fixed
// start set; see the header).
int RelativePoseEstimator::EstimateWithPoses(const std::vector<int>& sample, const Model* current,
                                             std::vector<Model>* models) const {
  const bool minimal = current == nullptr;
  std::vector<PluckerLine> l1, l2;
  l1.reserve(sample.size());
  l2.reserve(sample.size());
  for (int i : sample) {
    l1.push_back(lines1_[i]);
    l2.push_back(lines2_[i]);
  }
  std::vector<Rigid3d> poses;
  unsigned unobservable = kObservableAll;
  if (solver_ == MinimalSolver::kCentral5pt) {
    if (!CentralRelativePose5pt(CentralRelativePose5ptOptions(), l1, l2, &poses).ok()) return 0;
    unobservable = kTranslationScale;
  } else {
    const GeneralizedRelativePose6ptOptions six = SixPointOptions(minimal);
    const int num_spread = NumSpreadStarts(camera_class_);
    Status solved;
    if (!minimal && camera_class_ != CameraClass::kAxialFinite) {
      // Local optimisation below the linear minimum: the least squares from the current model (not the 25
      // fixed starts).
      solved = GeneralizedRelativePose6ptFromStarts(six, l1, l2, {ProjectToSO3(current->rotation)}, &poses);
    } else if (minimal && num_spread > 0) {
      solved = GeneralizedRelativePose6ptFromStarts(six, l1, l2, SpreadStarts(sample, num_spread), &poses);
    } else {
      solved = GeneralizedRelativePose6pt(six, l1, l2, &poses);
    }
    if (!solved.ok()) return 0;
  }
  std::vector<RelativePoseCandidate> candidates(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    candidates[k].cam2_from_cam1 = poses[k];
    candidates[k].unobservable = unobservable;
  }
  return SelectCandidates(sample, &candidates, models);
}

int RelativePoseEstimator::EstimateMinimal(const std::vector<int>& sample, std::vector<Model>* models) const {
  models->clear();
  if (solver_ == MinimalSolver::kLinear) return EstimateLinear(sample, options_, models);
  return EstimateWithPoses(sample, nullptr, models);
}

int RelativePoseEstimator::EstimateNonMinimal(const std::vector<int>& sample, const Model& current,
                                              std::vector<Model>* models) const {
  models->clear();
  if (solver_ == MinimalSolver::kLinear || static_cast<int>(sample.size()) >= MinimalCorrespondences(camera_class_)) {
    if (camera_class_ != CameraClass::kXSlitFiniteInfinite && camera_class_ != CameraClass::kXSlitFiniteFinite) {
      return EstimateLinear(sample, options_, models);
    }
    LinearRelativePoseOptions options = options_;
    options.xslit_start_rotations.assign(1, ProjectToSO3(current.rotation));
    return EstimateLinear(sample, options, models);
  }
  return EstimateWithPoses(sample, &current, models);
}

double RelativePoseEstimator::Residual(const Model& model, int i) const {
  if (camera_class_ == CameraClass::kCentralInfinite) return UnsignedAngularGap(model, rays1_[i], rays2_[i]);
  return AngularError(model, rays1_[i], rays2_[i]);
}

}  // namespace ncsfm
