#ifndef NCSFM_DATA_GEN_NUMBER_TEXT_H_
#define NCSFM_DATA_GEN_NUMBER_TEXT_H_

#include <string>

namespace ncsfm {
namespace internal {

// The shortest decimal text that reads back as the same double (std::to_chars), e.g. "0.001",
// "30", "1e-05"; locale-independent, so it can go into files that must be reproducible.
std::string ShortestDouble(double value);

}  // namespace internal
}  // namespace ncsfm

#endif  // NCSFM_DATA_GEN_NUMBER_TEXT_H_
