#include "ncsfm/util/status.h"

namespace ncsfm {

const char* StatusCodeName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return "OK";
    case StatusCode::kInvalidArgument: return "Invalid argument";
    case StatusCode::kUnderdetermined: return "Under-determined";
    case StatusCode::kDegenerate: return "Degenerate";
    case StatusCode::kNoSolution: return "No solution";
    case StatusCode::kIoError: return "I/O error";
  }
  return "Unknown";
}

std::string Status::ToString() const {
  if (ok()) return "OK";
  return std::string(StatusCodeName(code_)) + ": " + message_;
}

}  // namespace ncsfm
