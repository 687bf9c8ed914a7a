#include "fuzz_support.h"

#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace ncsfm {
namespace fuzzing {
namespace {

using Limits = std::numeric_limits<double>;

// Finite values at the edges of double precision and of the geometry: signed zeros, subnormals, the
// neighbours of 0 and +-1, magnitudes whose squares (and fourth powers) underflow or overflow, exact
// and inexact large integers, and a few ordinary numbers so that rays can also be generic.
const std::array<double, 56>& Table() {
  static const std::array<double, 56> table = {
      0.0, -0.0, 1.0, -1.0, 2.0, -2.0, 0.5, 3.0, 10.0, -10.0, 0.1, 1.0 / 3.0, M_PI, 0.7071067811865476,
      1e-300, -1e-300, 1e300, -1e300, 1e-150, 1e150, 1e-8, 1e8, 1e-16, 1e16,
      Limits::min(), -Limits::min(), Limits::denorm_min(), -Limits::denorm_min(), Limits::min() / 1024.0,
      Limits::max(), -Limits::max(),
      std::nextafter(1.0, 0.0), std::nextafter(1.0, 2.0), std::nextafter(-1.0, 0.0), std::nextafter(-1.0, -2.0),
      1.0 + 1e-12, 1.0 - 1e-9, 1e-12, 1e-6, 1e6,
      9007199254740992.0 /* 2^53 */, 9007199254740994.0, -9007199254740992.0, 9223372036854775808.0 /* 2^63 */,
      2147483648.0 /* 2^31 */, 2147483647.0, -2147483648.0, 4294967296.0,
      1.3407807929942596e154 /* sqrt(DBL_MAX) */, 1.4916681462400413e-154 /* sqrt(DBL_MIN) */,
      5.643803094122362e102 /* cbrt(DBL_MAX) */, 1e-100, 1e100, 123456789.123, -0.25, 7.0};
  return table;
}

std::string& ScratchDir() {
  static std::string dir;
  return dir;
}

void RemoveScratchDir() {
  std::error_code ignored;
  if (!ScratchDir().empty()) std::filesystem::remove_all(ScratchDir(), ignored);
}

}  // namespace

void ContractViolation(const char* file, int line, const char* condition, const std::string& detail) {
  std::fprintf(stderr, "\n==== ncsfm fuzz contract violated at %s:%d\n==== condition: %s\n==== %s\n", file, line,
               condition, detail.c_str());
  std::fflush(stderr);
  std::abort();
}

bool Verbose() {
  static const bool verbose = [] {
    const char* v = std::getenv("NCSFM_FUZZ_VERBOSE");
    return v != nullptr && *v != '\0' && std::strcmp(v, "0") != 0;
  }();
  return verbose;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

bool SameBits(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return SameBits(a.x(), b.x()) && SameBits(a.y(), b.y()) && SameBits(a.z(), b.z());
}

bool SameRay(const Ray& a, const Ray& b) { return SameBits(a.origin, b.origin) && SameBits(a.direction, b.direction); }

std::string ToText(const Eigen::Vector3d& v) {
  std::string s = "(";
  for (int i = 0; i < 3; ++i) {
    char buffer[32];
    const auto r = std::to_chars(buffer, buffer + sizeof(buffer), v[i]);
    if (i > 0) s += ", ";
    s.append(buffer, r.ptr);
  }
  return s + ")";
}

bool IsRotation(const Eigen::Matrix3d& rotation, double tolerance) {
  if (!rotation.allFinite()) return false;
  const double error = (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  return error <= tolerance && rotation.determinant() > 0.0;
}

bool IsFinite(const Rigid3d& pose) { return pose.rotation.allFinite() && pose.translation.allFinite(); }

std::string ScratchPath(const std::string& name) {
  if (ScratchDir().empty()) {
    // The writers fsync: on tmpfs that is free, on a disk it would dominate the run time.
    const char* tmp = std::getenv("TMPDIR");
    std::string base = tmp != nullptr && *tmp != '\0' ? tmp : "/dev/shm";
    struct stat st;
    if (::stat(base.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || ::access(base.c_str(), W_OK) != 0) base = "/tmp";
    std::string pattern = base + "/ncsfm_fuzz_XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) {
      ContractViolation(__FILE__, __LINE__, "mkdtemp", "cannot create a scratch directory under " + base);
    }
    ScratchDir() = pattern;
    std::atexit(&RemoveScratchDir);
  }
  return ScratchDir() + "/" + name;
}

void WriteBytes(const std::string& path, const uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  const bool ok = f != nullptr && (size == 0 || std::fwrite(data, 1, size, f) == size);
  if (f != nullptr && std::fclose(f) != 0) {
    ContractViolation(__FILE__, __LINE__, "fclose", "cannot write " + path);
  }
  if (!ok) ContractViolation(__FILE__, __LINE__, "fwrite", "cannot write " + path);
}

std::vector<std::string_view> SplitLines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    lines.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return lines;
}

void CheckErrorMessage(const std::string& error, const std::string& name, std::size_t num_lines) {
  const std::string detail = "message: " + error;
  NCSFM_FUZZ_CHECK(error.compare(0, name.size() + 1, name + ":") == 0, detail);
  std::size_t p = name.size() + 1;
  if (p < error.size() && error[p] >= '0' && error[p] <= '9') {
    std::size_t line = 0;
    while (p < error.size() && error[p] >= '0' && error[p] <= '9') {
      NCSFM_FUZZ_CHECK(line < (std::size_t{1} << 40), detail);
      line = line * 10 + static_cast<std::size_t>(error[p++] - '0');
    }
    NCSFM_FUZZ_CHECK(line >= 1 && line <= num_lines, detail + " (the input has " + std::to_string(num_lines) + " lines)");
    NCSFM_FUZZ_CHECK(p < error.size() && error[p] == ':', detail);
    ++p;
  }
  NCSFM_FUZZ_CHECK(error.size() > p + 1 && error[p] == ' ' && error[p + 1] != ' ', detail);
}

void CheckMetadata(const FileMetadata& metadata, const std::vector<std::string>& known_keys) {
  for (std::size_t i = 0; i < metadata.size(); ++i) {
    const auto& [key, value] = metadata[i];
    const std::string detail = "metadata entry " + std::to_string(i) + ": '" + key + "' = '" + value + "'";
    NCSFM_FUZZ_CHECK(IsValidMetadataKey(key), detail);
    NCSFM_FUZZ_CHECK(value.find_first_of("\r\n") == std::string::npos, detail);
    if (!value.empty()) {
      NCSFM_FUZZ_CHECK(value.front() != ' ' && value.front() != '\t', detail);
      NCSFM_FUZZ_CHECK(value.back() != ' ' && value.back() != '\t', detail);
    }
    for (const std::string& known : known_keys) {
      if (key != known) continue;
      for (std::size_t j = 0; j < i; ++j) NCSFM_FUZZ_CHECK(metadata[j].first != key, detail + " repeats a known key");
    }
  }
}

void CheckDataLine(std::string_view line, bool first_line, const double* values, int num_fields) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (first_line && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
  const std::string shown(line);
  const auto is_separator = [](char c) { return c == ' ' || c == '\t' || c == ','; };
  std::size_t p = 0;
  while (p < line.size() && (line[p] == ' ' || line[p] == '\t')) ++p;
  NCSFM_FUZZ_CHECK(p < line.size() && line[p] != '#', "a blank or comment line was read as data: '" + shown + "'");
  int count = 0;
  for (p = 0; p < line.size();) {
    while (p < line.size() && is_separator(line[p])) ++p;
    if (p == line.size()) break;
    std::size_t q = p;
    while (q < line.size() && !is_separator(line[q])) ++q;
    const std::string token(line.substr(p, q - p));
    NCSFM_FUZZ_CHECK(count < num_fields, "more fields than expected in '" + shown + "'");
    char* end = nullptr;
    // glibc's strtod rounds correctly and returns a zero of the literal's sign on underflow.
    const double expected = std::strtod(token.c_str(), &end);
    NCSFM_FUZZ_CHECK(end == token.c_str() + token.size(), "strtod does not read all of '" + token + "'");
    NCSFM_FUZZ_CHECK(SameBits(expected, values[count]),
                     "field " + std::to_string(count + 1) + " '" + token + "' read as " +
                         ToText(Eigen::Vector3d::Constant(values[count])) + ", strtod gives " +
                         ToText(Eigen::Vector3d::Constant(expected)));
    ++count;
    p = q;
  }
  NCSFM_FUZZ_CHECK(count == num_fields, "wrong number of fields in '" + shown + "'");
}

uint8_t FuzzedDataReader::Byte() { return pos_ < size_ ? data_[pos_++] : 0; }

double FuzzedDataReader::Double() {
  constexpr int kSpecialEnd = 192, kIntegerEnd = 224, kRawEnd = 253;
  constexpr int kIntegerOffset = 208;
  const int tag = Byte();
  if (tag < kSpecialEnd) return Table()[static_cast<std::size_t>(tag) % Table().size()];
  if (tag < kIntegerEnd) return static_cast<double>(tag - kIntegerOffset);
  if (tag < kRawEnd) {
    uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits |= static_cast<uint64_t>(Byte()) << (8 * i);
    double v;
    std::memcpy(&v, &bits, sizeof(v));
    return v;
  }
  if (tag == kRawEnd) return Limits::quiet_NaN();
  return tag == kRawEnd + 1 ? Limits::infinity() : -Limits::infinity();
}

Eigen::Vector3d FuzzedDataReader::Vector3() {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = Double();
  return v;
}

double FuzzedDataReader::FiniteDouble() {
  const double v = Double();
  return std::isfinite(v) ? v : 1.0;
}

Rigid3d FuzzedDataReader::Pose() {
  Eigen::Vector4d coefficients;  // x, y, z, w, decoded in this order
  for (int i = 0; i < 4; ++i) coefficients[i] = FiniteDouble();
  const Eigen::Quaterniond q(coefficients);
  const double norm = q.norm();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  if (std::isfinite(norm) && norm > 0.0) rotation = Eigen::Quaterniond(q.coeffs() / norm).toRotationMatrix();
  return Rigid3d(rotation, Vector3());
}

}  // namespace fuzzing
}  // namespace ncsfm
