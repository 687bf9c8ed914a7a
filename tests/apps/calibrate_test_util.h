#ifndef NCSFM_TESTS_APPS_CALIBRATE_TEST_UTIL_H_
#define NCSFM_TESTS_APPS_CALIBRATE_TEST_UTIL_H_

// Helpers of the ncsfm_calibrate end-to-end tests: run a command, capture its output, compare a result
// file with data_gen's ground truth.

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "ncsfm/io/result_json.h"

namespace ncsfm {
namespace testing_calibrate {

inline std::string TempDir() {
  const char* dir = std::getenv("TEST_TMPDIR");
  std::string d = dir ? dir : ::testing::TempDir();
  std::filesystem::create_directories(d);
  return d;
}

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout + stderr
};

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

inline CommandResult RunCommand(const std::string& command) {
  CommandResult run;
  const std::string log = TempDir() + "/command.log";
  const int status = std::system((command + " > " + log + " 2>&1").c_str());
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.output = ReadText(log);
  return run;
}

// Angle (degrees) of R_a^T R_b.
inline double RotationErrorDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return std::acos(std::clamp(((a.transpose() * b).trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI;
}

}  // namespace testing_calibrate
}  // namespace ncsfm

#endif  // NCSFM_TESTS_APPS_CALIBRATE_TEST_UTIL_H_
