#ifndef NCSFM_UTIL_RANDOM_H_
#define NCSFM_UTIL_RANDOM_H_

#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ncsfm {

// [0, 1) from the top 53 bits of a 64-bit random word.
inline double UnitIntervalFromBits(uint64_t bits) { return static_cast<double>(bits >> 11) * (1.0 / 9007199254740992.0); }

// Shoemake's uniform unit quaternion (Haar measure on SO(3) for u1, u2, u3 uniform in [0, 1)); unit up to
// round-off (not renormalised).
inline Eigen::Quaterniond ShoemakeQuaternion(double u1, double u2, double u3) {
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  return Eigen::Quaterniond(b * std::cos(2.0 * M_PI * u3), a * std::sin(2.0 * M_PI * u2),
                            a * std::cos(2.0 * M_PI * u2), b * std::sin(2.0 * M_PI * u3));
}

// Seeded pseudo-random source. Deterministic by construction: the same seed gives the same
// sequence on every platform (std::mt19937_64 is fully specified; the distributions below are
// written out by hand because std::normal_distribution & co. are implementation-defined).
class Random {
 public:
  explicit Random(uint64_t seed = 0) : engine_(seed) {}

  // Uniform in [0, 1).
  double Uniform() { return UnitIntervalFromBits(engine_()); }
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [0, n), n > 0.
  uint64_t UniformInt(uint64_t n) { return static_cast<uint64_t>(Uniform() * static_cast<double>(n)) % n; }
  // Standard normal (Box-Muller, one value per call).
  double Normal();
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }

  Eigen::Vector3d UniformVector3(double lo, double hi) {
    const double x = Uniform(lo, hi), y = Uniform(lo, hi), z = Uniform(lo, hi);
    return Eigen::Vector3d(x, y, z);
  }
  Eigen::Vector3d NormalVector3(double stddev = 1.0) {
    const double x = Normal(0, stddev), y = Normal(0, stddev), z = Normal(0, stddev);
    return Eigen::Vector3d(x, y, z);
  }
  // Uniformly distributed unit vector.
  Eigen::Vector3d UnitVector3();
  // Uniformly distributed rotation (Haar measure on SO(3)).
  Eigen::Matrix3d UniformRotation();
  // Rotation by an angle (radians) drawn uniformly in [0, max_angle_rad] about a uniform axis.
  Eigen::Matrix3d RandomRotation(double max_angle_rad);
  // Rotation by exactly angle_rad about a uniform axis.
  Eigen::Matrix3d RotationWithAngle(double angle_rad);

  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace ncsfm

#endif  // NCSFM_UTIL_RANDOM_H_
