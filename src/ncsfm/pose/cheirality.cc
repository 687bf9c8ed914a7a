#include "ncsfm/pose/cheirality.h"

#include <algorithm>

#include "ncsfm/geometry/triangulation.h"

namespace ncsfm {

void EvaluateCheirality(const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                        const CheiralityOptions& options, std::vector<RelativePoseCandidate>* candidates) {
  const size_t n = std::min(rays1.size(), rays2.size());
  const size_t want = options.max_tested > 0 ? std::min<size_t>(n, options.max_tested) : n;
  for (RelativePoseCandidate& c : *candidates) {
    c.num_in_front = 0;
    c.num_tested = 0;
    for (size_t k = 0; k < want; ++k) {
      const size_t i = want == n ? k : (k * n) / want;
      TwoRayTriangulation t;
      if (!TriangulateMidpoint(rays1[i].Transformed(c.cam2_from_cam1), rays2[i], &t, options.parallel_tol)) continue;
      ++c.num_tested;
      if (t.in_front()) ++c.num_in_front;
    }
  }
}

int RankCandidates(const CandidateRankingOptions& options, std::vector<RelativePoseCandidate>* candidates) {
  if (candidates->empty()) return 0;
  double best = candidates->front().algebraic_residual;
  for (const RelativePoseCandidate& c : *candidates) best = std::min(best, c.algebraic_residual);
  const double gate = std::max(options.residual_relative * best, best + options.residual_absolute);
  candidates->erase(std::remove_if(candidates->begin(), candidates->end(),
                                   [gate](const RelativePoseCandidate& c) { return !(c.algebraic_residual <= gate); }),
                    candidates->end());
  std::stable_sort(candidates->begin(), candidates->end(),
                   [](const RelativePoseCandidate& a, const RelativePoseCandidate& b) {
                     // Compare in-front fractions without division: a.f/a.n vs b.f/b.n.
                     const long lhs = static_cast<long>(a.num_in_front) * std::max(b.num_tested, 1);
                     const long rhs = static_cast<long>(b.num_in_front) * std::max(a.num_tested, 1);
                     if (lhs != rhs) return lhs > rhs;
                     return a.algebraic_residual < b.algebraic_residual;
                   });
  return static_cast<int>(candidates->size());
}

}  // namespace ncsfm
