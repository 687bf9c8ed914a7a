#include "ncsfm/camera/polynomial.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace ncsfm {
namespace internal {

double EvaluatePolynomial(const std::vector<double>& coeffs, double x) {
  double value = 0.0;
  for (auto it = coeffs.rbegin(); it != coeffs.rend(); ++it) value = value * x + *it;
  return value;
}

double EvaluatePolynomialDerivative(const std::vector<double>& coeffs, double x) {
  double value = 0.0;
  for (size_t i = coeffs.size(); i-- > 1;) value = value * x + static_cast<double>(i) * coeffs[i];
  return value;
}

std::vector<double> RealPolynomialRoots(const std::vector<double>& coeffs, double imag_tolerance) {
  std::vector<double> roots;
  for (double c : coeffs) {
    if (!std::isfinite(c)) return roots;
  }
  int n = static_cast<int>(coeffs.size()) - 1;
  while (n >= 0 && coeffs[n] == 0.0) --n;
  if (n <= 0) return roots;
  // Roots at zero: strip trailing zero low-order coefficients.
  int low = 0;
  while (low < n && coeffs[low] == 0.0) ++low;
  for (int i = 0; i < low; ++i) roots.push_back(0.0);
  const int degree = n - low;
  if (degree > 0) {
    const double lead = coeffs[n];
    double sigma = 0.0;
    for (int i = low; i < n; ++i) {
      sigma = std::max(sigma, std::pow(std::abs(coeffs[i] / lead), 1.0 / (n - i)));
    }
    if (!(sigma > 0.0) || !std::isfinite(sigma)) sigma = 1.0;
    // Monic polynomial in y = x / sigma: y^d + sum_k q_k y^k with q_k = c_{low+k} sigma^(low+k-n) / lead.
    Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(degree, degree);
    for (int k = 0; k < degree; ++k) {
      const double q = coeffs[low + k] / lead * std::pow(sigma, static_cast<double>(low + k - n));
      companion(k, degree - 1) = -q;
      if (k > 0) companion(k, k - 1) = 1.0;
    }
    Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, /*computeEigenvectors=*/false);
    if (solver.info() == Eigen::Success) {
      const std::vector<double> reduced(coeffs.begin() + low, coeffs.begin() + n + 1);
      for (int k = 0; k < degree; ++k) {
        const std::complex<double> y = solver.eigenvalues()[k];
        if (std::abs(y.imag()) > imag_tolerance * (1.0 + std::abs(y))) continue;
        double x = y.real() * sigma;
        // Newton polish on the (zero-root-free) polynomial; keep the best iterate.
        double best_x = x, best_f = std::abs(EvaluatePolynomial(reduced, x));
        for (int it = 0; it < 8 && best_f > 0.0; ++it) {
          const double d = EvaluatePolynomialDerivative(reduced, x);
          if (d == 0.0) break;
          x -= EvaluatePolynomial(reduced, x) / d;
          const double f = std::abs(EvaluatePolynomial(reduced, x));
          if (!(f < best_f)) break;
          best_x = x;
          best_f = f;
        }
        roots.push_back(best_x);
      }
    }
  }
  std::sort(roots.begin(), roots.end());
  return roots;
}

double SmallestRootInInterval(const std::vector<double>& coeffs, double lo, double hi) {
  for (double r : RealPolynomialRoots(coeffs)) {
    if (r > lo && r < hi) return r;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace internal
}  // namespace ncsfm
