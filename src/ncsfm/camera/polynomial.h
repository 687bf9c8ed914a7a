#ifndef NCSFM_CAMERA_POLYNOMIAL_H_
#define NCSFM_CAMERA_POLYNOMIAL_H_

#include <vector>

namespace ncsfm {
namespace internal {

// p(x) = c[0] + c[1] x + ... + c[n] x^n (coefficients in ascending order), by Horner's rule.
double EvaluatePolynomial(const std::vector<double>& coeffs, double x);
// p'(x).
double EvaluatePolynomialDerivative(const std::vector<double>& coeffs, double x);

// The real roots of p (ascending coefficients), sorted ascending, each listed once per multiplicity found.
// Method: drop exactly-zero leading coefficients, scale x = sigma y with sigma the Fujiwara-type root bound
// max_i |c_i / c_n|^(1 / (n - i)) so that the monic companion matrix has entries of magnitude <= 1, take its
// eigenvalues (Eigen's real Schur), keep those whose imaginary part is at most imag_tolerance * (1 + |root|)
// (in units of sigma), then polish each kept root by Newton's method on the original polynomial.
// Returns an empty vector for a constant or non-finite polynomial.
std::vector<double> RealPolynomialRoots(const std::vector<double>& coeffs, double imag_tolerance = 1e-7);

// The smallest root of p in (lo, hi), or +infinity if there is none.
double SmallestRootInInterval(const std::vector<double>& coeffs, double lo, double hi);

}  // namespace internal
}  // namespace ncsfm

#endif  // NCSFM_CAMERA_POLYNOMIAL_H_
