#ifndef NCSFM_FUZZ_FUZZ_SUPPORT_H_
#define NCSFM_FUZZ_FUZZ_SUPPORT_H_

// Helpers shared by the libFuzzer targets in fuzz/ (never installed, never linked into the library).
//
// Every target checks a CONTRACT, not only "no crash": NCSFM_FUZZ_CHECK prints the broken condition and
// aborts, so libFuzzer saves the input as a crash reproducer (fuzz/README.md).
//
// Decoding is sequenced (never several reads in one expression whose order C++ leaves open), so a
// reproducer means the same rays with any compiler.
//
// FuzzedDataReader turns the fuzz bytes into numbers that reach the corners of floating point: a tag
// byte per double picks a finite special value (0, -0, +-1e-300, +-1e300, subnormals, nextafter around 0
// and 1, 2^53, sqrt(DBL_MAX), ...; the table is in fuzz_support.cc), a small integer, 8 raw bytes, or
// NaN / +-inf.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/io/file_metadata.h"
#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {
namespace fuzzing {

[[noreturn]] void ContractViolation(const char* file, int line, const char* condition, const std::string& detail);

#define NCSFM_FUZZ_CHECK(condition, detail)                                                \
  do {                                                                                     \
    if (!(condition)) ::ncsfm::fuzzing::ContractViolation(__FILE__, __LINE__, #condition, (detail)); \
  } while (0)

// Whether NCSFM_FUZZ_VERBOSE is set (to anything but "" or "0"): targets then print the decoded input
// and the result, to read a reproducer (`NCSFM_FUZZ_VERBOSE=1 ./fuzz_x crash-...`).
bool Verbose();

// Bit-for-bit equality (so 0 != -0 and NaN == the same NaN).
bool SameBits(double a, double b);
bool SameBits(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
bool SameRay(const Ray& a, const Ray& b);
// "(x, y, z)" with round-trip digits, for messages.
std::string ToText(const Eigen::Vector3d& v);

// Whether R is a finite rotation: |R^T R - I| entries <= tolerance and det > 0.
bool IsRotation(const Eigen::Matrix3d& rotation, double tolerance);
bool IsFinite(const Rigid3d& pose);

// A per-process scratch directory under $TMPDIR if set, else /dev/shm (tmpfs: the writers' fsync is free),
// else /tmp; created on the first call and removed with its files at exit (not after a crash, so
// scripts/fuzz.sh points TMPDIR into its own scratch space). Returns "<dir>/<name>".
std::string ScratchPath(const std::string& name);
// Writes `bytes` to `path` (truncating); aborts on failure, which would be an environment problem.
void WriteBytes(const std::string& path, const uint8_t* data, std::size_t size);

// ---- Checks shared by the table-file targets (ray files, match files).

// The lines of `text` as the table reader counts them ("\n"-terminated; a last line needs no newline).
std::vector<std::string_view> SplitLines(std::string_view text);
// A reader's message is "<name>: <reason>" or "<name>:<line>: <reason>" with 1 <= line <= num_lines and a
// nonempty reason.
void CheckErrorMessage(const std::string& error, const std::string& name, std::size_t num_lines);
// Metadata as the reader promises it: valid keys, values without line breaks or surrounding blanks, each
// of `known_keys` at most once.
void CheckMetadata(const FileMetadata& metadata, const std::vector<std::string>& known_keys);
// Independent oracle for one parsed data line: it is not blank or a comment, splits (blanks and commas)
// into exactly num_fields tokens, and strtod reads each token to the same bits as values[k] (both round
// correctly; a literal too small for a double is a zero of its sign for both).
void CheckDataLine(std::string_view line, bool first_line, const double* values, int num_fields);

class FuzzedDataReader {
 public:
  FuzzedDataReader(const uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool empty() const { return pos_ >= size_; }
  std::size_t remaining() const { return empty() ? 0 : size_ - pos_; }

  // The next byte, 0 once the input is exhausted.
  uint8_t Byte();
  // Byte() % n, for n in [1, 256].
  int Below(int n) { return Byte() % n; }
  bool Bool() { return (Byte() & 1) != 0; }

  // One tag byte, then:
  //   [0, 192)   a finite special value, table[tag % size] (fuzz_support.cc);
  //   [192, 224) the integer tag - 208 (-16 .. 15);
  //   [224, 253) 8 raw bytes, little endian (any bit pattern: NaN payloads, subnormals, ...);
  //   253, 254, 255: NaN, +inf, -inf.
  double Double();
  // Double() restricted to finite values (non-finite ones map to 1).
  double FiniteDouble();
  Eigen::Vector3d Vector3();
  // A rotation from a decoded quaternion (identity if it is zero or not finite) and a translation.
  Rigid3d Pose();

 private:
  const uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace fuzzing
}  // namespace ncsfm

#endif  // NCSFM_FUZZ_FUZZ_SUPPORT_H_
