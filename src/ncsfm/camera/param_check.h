#ifndef NCSFM_CAMERA_PARAM_CHECK_H_
#define NCSFM_CAMERA_PARAM_CHECK_H_

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ncsfm {
namespace internal {

// Small validation helpers shared by the camera models: each writes "<name>: <reason>" and returns false.

inline bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

inline bool CheckFinite(const std::string& name, double value, std::string* error) {
  return std::isfinite(value) || Fail(error, name + ": must be a finite number");
}

inline bool CheckPositive(const std::string& name, double value, std::string* error) {
  if (!CheckFinite(name, value, error)) return false;
  return value > 0.0 || Fail(error, name + ": must be > 0, got " + std::to_string(value));
}

// Finite, and so is its squared length (the models square lengths: a component of 1e308 passed allFinite() but
// made |v| infinite and the canonical frame NaN; found by fuzz/camera_file).
inline bool CheckFiniteVector(const std::string& name, const Eigen::Vector3d& value, std::string* error) {
  if (!value.allFinite()) return Fail(error, name + ": must be finite");
  return std::isfinite(value.squaredNorm()) || Fail(error, name + ": too large (its squared length overflows)");
}

inline bool CheckNonZeroVector(const std::string& name, const Eigen::Vector3d& value, std::string* error) {
  if (!CheckFiniteVector(name, value, error)) return false;
  return value.norm() > 0.0 || Fail(error, name + ": must be a nonzero vector");
}

inline bool CheckImageSize(int width, int height, std::string* error) {
  if (width <= 0) return Fail(error, "width: must be > 0, got " + std::to_string(width));
  if (height <= 0) return Fail(error, "height: must be > 0, got " + std::to_string(height));
  return true;
}

inline bool CheckParamCount(size_t expected, size_t actual, std::string* error) {
  return expected == actual || Fail(error, "params: expected " + std::to_string(expected) + " values, got " +
                                               std::to_string(actual));
}

}  // namespace internal
}  // namespace ncsfm

#endif  // NCSFM_CAMERA_PARAM_CHECK_H_
