#include "ncsfm/pose/axis_shift.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace ncsfm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The offsets s with p + q s > 0, intersected into [*lo, *hi] (open bounds; an empty result has lo >= hi).
void Restrict(double p, double q, double* lo, double* hi) {
  if (q > 0.0) {
    *lo = std::max(*lo, -p / q);
  } else if (q < 0.0) {
    *hi = std::min(*hi, -p / q);
  } else if (!(p > 0.0)) {
    *hi = *lo;  // never in front
  }
}

}  // namespace

bool ChooseShiftAlongAxis(const Rigid3d& cam2_from_cam1, const Eigen::Vector3d& axis_in_view2,
                          const std::vector<Ray>& rays1, const std::vector<Ray>& rays2, const std::vector<int>* subset,
                          AxisShiftChoice* choice, double parallel_tol) {
  if (!axis_in_view2.allFinite() || axis_in_view2.squaredNorm() == 0.0) return false;
  const Eigen::Vector3d& axis = axis_in_view2;
  const size_t n = subset ? subset->size() : std::min(rays1.size(), rays2.size());
  // Events of the sweep: (offset, +1) where an interval opens, (offset, -1) where it closes.
  std::vector<std::pair<double, int>> events;
  events.reserve(2 * n);
  std::vector<double> finite_ends;
  finite_ends.reserve(2 * n);
  int num_tested = 0, num_always = 0;
  for (size_t k = 0; k < n; ++k) {
    const size_t i = subset ? static_cast<size_t>((*subset)[k]) : k;
    if (i >= rays1.size() || i >= rays2.size()) continue;
    // Ray 1 in frame 2 (its origin moves by s * axis with the shift) and ray 2, as in TriangulateMidpoint:
    // depth1 = (c e - b f) / det, depth2 = (b e - a f) / det with w = o2 - o1 - s axis, e = d1.w, f = d2.w.
    const Eigen::Vector3d o1 = cam2_from_cam1 * rays1[i].origin;
    const Eigen::Vector3d d1 = cam2_from_cam1.rotation * rays1[i].direction;
    const Eigen::Vector3d& o2 = rays2[i].origin;
    const Eigen::Vector3d& d2 = rays2[i].direction;
    const double a = d1.dot(d1), b = d1.dot(d2), c = d2.dot(d2);
    const double det = a * c - b * b;
    if (!(det > parallel_tol * parallel_tol * a * c) || !std::isfinite(det)) continue;
    const Eigen::Vector3d w = o2 - o1;
    const double e0 = d1.dot(w), f0 = d2.dot(w);
    const double e1 = -d1.dot(axis), f1 = -d2.dot(axis);  // de/ds, df/ds
    const double p1 = (c * e0 - b * f0) / det, q1 = (c * e1 - b * f1) / det;
    const double p2 = (b * e0 - a * f0) / det, q2 = (b * e1 - a * f1) / det;
    if (!std::isfinite(p1) || !std::isfinite(q1) || !std::isfinite(p2) || !std::isfinite(q2)) continue;
    ++num_tested;
    double lo = -kInf, hi = kInf;
    Restrict(p1, q1, &lo, &hi);
    Restrict(p2, q2, &lo, &hi);
    if (!(lo < hi)) continue;
    if (lo == -kInf && hi == kInf) {
      ++num_always;
      continue;
    }
    events.emplace_back(lo, +1);
    events.emplace_back(hi, -1);
    if (std::isfinite(lo)) finite_ends.push_back(lo);
    if (std::isfinite(hi)) finite_ends.push_back(hi);
  }
  if (num_tested == 0) return false;
  // Closing events sort before opening ones at the same offset: the intervals are open.
  std::sort(events.begin(), events.end(), [](const std::pair<double, int>& x, const std::pair<double, int>& y) {
    return x.first != y.first ? x.first < y.first : x.second < y.second;
  });
  // Sweep: the count on (events[k].first, events[k + 1].first) after applying event k. The region before the
  // first event has the count of the intervals open at -infinity.
  int open = num_always;
  for (const auto& ev : events) {
    if (ev.first == -kInf && ev.second > 0) ++open;
  }
  int best = -1;
  double best_lo = 0.0, best_hi = 0.0;
  auto better = [&](int count, double lo, double hi) {
    if (count != best) return count > best;
    const bool has_zero = lo < 0.0 && 0.0 < hi, best_has_zero = best_lo < 0.0 && 0.0 < best_hi;
    if (has_zero != best_has_zero) return has_zero;
    return hi - lo > best_hi - best_lo;  // ties in width (two infinite ones): keep the lower
  };
  auto consider = [&](int count, double lo, double hi) {
    if (!(lo < hi)) return;
    if (better(count, lo, hi)) {
      best = count;
      best_lo = lo;
      best_hi = hi;
    }
  };
  double region_lo = -kInf;
  for (const auto& ev : events) {
    if (ev.first == -kInf) continue;  // already counted
    consider(open, region_lo, ev.first);
    open += ev.second;
    region_lo = ev.first;
  }
  consider(open, region_lo, kInf);
  if (best < 0) return false;

  double shift = 0.0;
  if (!(best_lo < 0.0 && 0.0 < best_hi)) {
    if (std::isfinite(best_lo) && std::isfinite(best_hi)) {
      shift = 0.5 * (best_lo + best_hi);
    } else {
      double scale = 0.0;
      if (!finite_ends.empty()) {
        const auto mm = std::minmax_element(finite_ends.begin(), finite_ends.end());
        scale = *mm.second - *mm.first;
      }
      const double end = std::isfinite(best_lo) ? best_lo : best_hi;
      if (!(scale > 0.0)) scale = std::abs(end) > 0.0 ? std::abs(end) : 1.0;
      shift = std::isfinite(best_lo) ? best_lo + scale : best_hi - scale;
    }
  }
  choice->shift = shift;
  choice->lower = best_lo;
  choice->upper = best_hi;
  choice->num_in_front = best;
  choice->num_tested = num_tested;
  return true;
}

bool AxesCoincideCanonical(const Rigid3d& cam2_from_cam1, double angle_tol, double offset_tol) {
  const Eigen::Vector3d z = cam2_from_cam1.rotation.col(2);
  // sin of the angle between R e3 and the z axis (either sign).
  const double sin_angle = std::hypot(z.x(), z.y());
  const double offset = std::hypot(cam2_from_cam1.translation.x(), cam2_from_cam1.translation.y());
  return std::isfinite(sin_angle) && std::isfinite(offset) && sin_angle <= std::sin(angle_tol) && offset <= offset_tol;
}

}  // namespace ncsfm
