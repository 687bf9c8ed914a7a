#ifndef NCSFM_TESTING_SANITIZERS_H_
#define NCSFM_TESTING_SANITIZERS_H_

// How the unit tests scale their work in the AddressSanitizer build (scripts/sanitize.sh).
//
// Under ASan + UBSan our numerical code runs 15-30x slower than in Release (measured per test case,
// 2026-12-24: the x-slit pose tests 27x), and repeating the same code paths on more seeded problems finds no
// memory error or undefined behaviour that the first few do not. So, in that build only:
//  - a loop whose every trial makes its own assertions runs SanitizerTrials(n) trials instead of n;
//  - a statistical test (its assertion is a rate, a spread or a bound over many trials, calibrated for the
//    Release trial count) is skipped with NCSFM_SKIP_STATISTICAL_TEST_UNDER_SANITIZERS(): its code paths run
//    under the sanitizers in the other tests of its file, and the Release suite checks the statistic.
// Everything else, and every test in the Release suite, is unchanged.

#if defined(__SANITIZE_ADDRESS__)
#define NCSFM_TESTING_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NCSFM_TESTING_UNDER_ASAN 1
#endif
#endif
#ifndef NCSFM_TESTING_UNDER_ASAN
#define NCSFM_TESTING_UNDER_ASAN 0
#endif

namespace ncsfm {
namespace testing_sanitizers {

// True when this translation unit is compiled with AddressSanitizer (GCC or clang).
inline constexpr bool kUnderSanitizers = NCSFM_TESTING_UNDER_ASAN != 0;

// `trials` in a normal build; under the sanitizers a tenth of it, but at least min(trials, `minimum`).
constexpr int SanitizerTrials(int trials, int minimum = 3) {
  if (!kUnderSanitizers) return trials;
  const int floor = trials < minimum ? trials : minimum;
  return trials / 10 > floor ? trials / 10 : floor;
}

}  // namespace testing_sanitizers
}  // namespace ncsfm

// At the start of a statistical test's body (needs <gtest/gtest.h>): skips it under the sanitizers.
#define NCSFM_SKIP_STATISTICAL_TEST_UNDER_SANITIZERS()                                                     \
  do {                                                                                                     \
    if (::ncsfm::testing_sanitizers::kUnderSanitizers) {                                                   \
      GTEST_SKIP() << "statistical test (a rate, spread or bound over many trials): checked in the "       \
                      "Release suite; under the sanitizers its code paths run in this file's other tests"; \
    }                                                                                                      \
  } while (0)

#endif  // NCSFM_TESTING_SANITIZERS_H_
