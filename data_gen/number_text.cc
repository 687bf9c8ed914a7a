#include "data_gen/number_text.h"

#include <charconv>

namespace ncsfm {
namespace internal {

std::string ShortestDouble(double value) {
  char buffer[64];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, r.ptr);
}

}  // namespace internal
}  // namespace ncsfm
