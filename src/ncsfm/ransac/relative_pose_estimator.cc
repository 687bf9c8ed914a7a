#include "ncsfm/ransac/relative_pose_estimator.h"

#include <cmath>
#include <utility>

#include "ncsfm/pose/angular_error.h"
#include "ncsfm/pose/cheirality.h"

namespace ncsfm {

RelativePoseEstimator::RelativePoseEstimator(CameraClass camera_class, const LinearRelativePoseOptions& options,
                                             const CanonicalFrame& frame1, const CanonicalFrame& frame2,
                                             std::vector<Ray> rays1, std::vector<Ray> rays2)
    : kMinNumSamples(MinimalCorrespondences(camera_class)),
      camera_class_(camera_class),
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
    const double extent = std::sqrt(sum_sq / (2.0 * rays1_.size()));
    if (extent > 0.0) max_baseline_ = kMaxBaselineToCameraExtent * extent;
  }
}

int RelativePoseEstimator::EstimateMinimal(const std::vector<int>& sample, std::vector<Model>* models) const {
  return EstimateNonMinimal(sample, models);
}

int RelativePoseEstimator::EstimateNonMinimal(const std::vector<int>& sample, std::vector<Model>* models) const {
  models->clear();
  std::vector<PluckerLine> l1, l2;
  std::vector<Ray> r1, r2;
  l1.reserve(sample.size());
  l2.reserve(sample.size());
  r1.reserve(sample.size());
  r2.reserve(sample.size());
  for (int i : sample) {
    l1.push_back(lines1_[i]);
    l2.push_back(lines2_[i]);
    r1.push_back(rays1_[i]);
    r2.push_back(rays2_[i]);
  }
  ReducedEssential essential;
  std::vector<RelativePoseCandidate> candidates;
  if (!LinearRelativePoseInCanonicalFrames(camera_class_, options_, l1, l2, frame1_, frame2_, &essential,
                                           &candidates)
           .ok()) {
    return 0;
  }
  CheiralityOptions cheirality;
  cheirality.max_tested = 0;
  EvaluateCheirality(r1, r2, cheirality, &candidates);
  RankCandidates(CandidateRankingOptions(), &candidates);
  if (candidates.empty()) return 0;
  // Keep every candidate as good as the best on cheirality (ties: e.g. the W = 0 pushbroom's twofold
  // ambiguity on a sample where it cannot be resolved).
  const RelativePoseCandidate& best = candidates.front();
  for (const RelativePoseCandidate& c : candidates) {
    if (static_cast<long>(c.num_in_front) * best.num_tested < static_cast<long>(best.num_in_front) * c.num_tested) break;
    if (max_baseline_ > 0.0 && !(c.cam2_from_cam1.translation.norm() <= max_baseline_)) continue;
    models->push_back(c.cam2_from_cam1);
  }
  return static_cast<int>(models->size());
}

double RelativePoseEstimator::Residual(const Model& model, int i) const {
  if (camera_class_ == CameraClass::kCentralInfinite) return UnsignedAngularGap(model, rays1_[i], rays2_[i]);
  return AngularError(model, rays1_[i], rays2_[i]);
}

}  // namespace ncsfm
