#ifndef NCSFM_UTIL_STATUS_H_
#define NCSFM_UTIL_STATUS_H_

#include <string>
#include <utility>

namespace ncsfm {

// Outcome of an operation that can fail on its data. ncsfm never throws across its API:
// expected failures (bad input, too few or degenerate correspondences) come back as a Status.
enum class StatusCode {
  kOk = 0,
  kInvalidArgument,   // malformed input: NaN, zero direction, wrong sizes, bad options
  kUnderdetermined,   // fewer correspondences than the minimal count
  kDegenerate,        // the data do not determine the answer (null space too large, ...)
  kNoSolution,        // the computation ran but produced no valid answer
  kIoError,           // a file could not be read or written
};

const char* StatusCodeName(StatusCode code);

class Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "Degenerate: all rays pass through one point" style.
  std::string ToString() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

}  // namespace ncsfm

#endif  // NCSFM_UTIL_STATUS_H_
