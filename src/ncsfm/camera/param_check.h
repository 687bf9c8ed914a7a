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

inline bool CheckFiniteVector(const std::string& name, const Eigen::Vector3d& value, std::string* error) {
  return value.allFinite() || Fail(error, name + ": must be finite");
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
