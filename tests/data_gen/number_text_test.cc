#include "data_gen/number_text.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

using internal::ShortestDouble;

TEST(ShortestDouble, WritesTheShortestText) {
  EXPECT_EQ(ShortestDouble(0.0), "0");
  EXPECT_EQ(ShortestDouble(30.0), "30");
  EXPECT_EQ(ShortestDouble(0.1), "0.1");
  EXPECT_EQ(ShortestDouble(1.0 / 800.0), "0.00125");
  EXPECT_EQ(ShortestDouble(-2.5), "-2.5");
  EXPECT_EQ(ShortestDouble(1e-5), "1e-05");
  EXPECT_EQ(ShortestDouble(180.0 / 4), "45");
}

TEST(ShortestDouble, ReadsBackBitForBit) {
  Random rng(1);
  for (int i = 0; i < 10000; ++i) {
    const double mantissa = rng.Normal();  // one draw per statement
    const double x = mantissa * std::pow(10.0, rng.Uniform(-30.0, 30.0));
    const std::string text = ShortestDouble(x);
    const double back = std::strtod(text.c_str(), nullptr);
    EXPECT_EQ(std::memcmp(&x, &back, sizeof(double)), 0) << text;
  }
  EXPECT_EQ(ShortestDouble(std::numeric_limits<double>::denorm_min()), "5e-324");
}

}  // namespace
}  // namespace ncsfm
