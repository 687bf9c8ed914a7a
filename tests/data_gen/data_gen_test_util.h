#ifndef NCSFM_TESTS_DATA_GEN_DATA_GEN_TEST_UTIL_H_
#define NCSFM_TESTS_DATA_GEN_DATA_GEN_TEST_UTIL_H_

// Helpers shared by the data_gen tests.

#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "data_gen/synthetic_world.h"
#include "ncsfm/geometry/generalized_essential.h"
#include "ncsfm/geometry/plucker_line.h"

namespace ncsfm {
namespace testing_data_gen {

// Same bits (distinguishes -0.0 from 0.0).
inline bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

inline bool SameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (!SameBits(a.data()[i], b.data()[i])) return false;
  }
  return true;
}

inline bool SameRays(const std::vector<Ray>& a, const std::vector<Ray>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!SameBits(a[i].origin, b[i].origin) || !SameBits(a[i].direction, b[i].direction)) return false;
  }
  return true;
}

// |L2^T E_n L1| for unit-direction lines: the distance between the two lines (view 1's moved into
// view 2) times the sine of their angle.
inline double EpipolarResidual(const Rigid3d& cam2_from_cam1, const Ray& ray1, const Ray& ray2) {
  const Matrix6d e = GeneralizedEssentialFromPose(cam2_from_cam1);
  return std::abs(GeneralizedEpipolarResidual(e, Ray(ray1.origin, ray1.direction.normalized()).ToPlucker(),
                                              Ray(ray2.origin, ray2.direction.normalized()).ToPlucker()));
}

// Default options of a family and seed. A family without a Sturm class (glc_epi, rays in one plane) gets
// its own motion, in_plane, under which every seed gives a 2-D scene (under the generic motion its
// points are on one line, if the views' planes meet in view: tested on their own).
inline WorldOptions Options(const std::string& family, uint64_t seed) {
  WorldOptions o;
  o.family = family;
  o.seed = seed;
  const WorldFamily* f = FindWorldFamily(family);
  if (f != nullptr && !f->camera_class.has_value()) o.motion = WorldMotion::kInPlane;
  return o;
}

// A fresh scratch directory per test under ::testing::TempDir() (CMake points TEST_TMPDIR into the
// build tree).
class ScratchDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::create_directories(::testing::TempDir());
    std::string pattern = ::testing::TempDir() + "ncsfm_data_gen_XXXXXX";
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr) << pattern << ": " << std::strerror(errno);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  bool ListDirEmpty() const { return std::filesystem::is_empty(dir_); }
  static std::string ReadAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  std::string dir_;
};

}  // namespace testing_data_gen
}  // namespace ncsfm

#endif  // NCSFM_TESTS_DATA_GEN_DATA_GEN_TEST_UTIL_H_
