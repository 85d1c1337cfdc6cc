// White-box tests of the closest-point helpers shared by SurfaceLocator and the benchmark.
#include "point_query.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace {

using polyfab::mapping::detail::radiusAbove;

TEST(RadiusAbove, IsTheNextFloatAboveLikeNextafter) {
  const float inf = std::numeric_limits<float>::infinity();
  auto expected = [&](double d) { return std::nextafter(static_cast<float>(d), inf); };
  for (double d : {0.0, -0.0, 1e-2, 1.0, 0.5, 3.0e38, 1e300, 1e-45, 1e-40,
                   double(std::numeric_limits<float>::max()), double(inf)})
    EXPECT_EQ(radiusAbove(d), expected(d)) << d;
  EXPECT_TRUE(std::isnan(radiusAbove(std::nan(""))));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> exponent(-40, 38), mantissa(1, 10);
  for (int i = 0; i < 100000; ++i) {
    const double d = mantissa(rng) * std::pow(10.0, exponent(rng));
    ASSERT_EQ(radiusAbove(d), expected(d)) << d;
    ASSERT_GE(double(radiusAbove(d)), d);
  }
}

}  // namespace
