#include "ncsfm/util/random.h"

#include <cmath>

namespace ncsfm {

double Random::Normal() {
  // Box-Muller; u1 in (0, 1] so the log is finite.
  const double u1 = 1.0 - Uniform();
  const double u2 = Uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

Eigen::Vector3d Random::UnitVector3() {
  for (;;) {
    const Eigen::Vector3d v = NormalVector3();
    const double n = v.norm();
    if (n > 1e-8) return v / n;
  }
}

Eigen::Matrix3d Random::UniformRotation() {
  const double u1 = Uniform(), u2 = Uniform(), u3 = Uniform();
  return ShoemakeQuaternion(u1, u2, u3).normalized().toRotationMatrix();
}

Eigen::Matrix3d Random::RandomRotation(double max_angle_rad) {
  return RotationWithAngle(Uniform(0.0, max_angle_rad));
}

Eigen::Matrix3d Random::RotationWithAngle(double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, UnitVector3()).toRotationMatrix();
}

}  // namespace ncsfm
