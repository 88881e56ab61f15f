#include <gtest/gtest.h>

#include <cmath>

#include "idem/core/random.hpp"

using namespace idem;

TEST(Random, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
}

TEST(Random, KnownFirstValueOfSplitMix64) {
  // Reference value of SplitMix64 seeded with 0 (Vigna's reference implementation), so that a
  // change of generator — which would change every shipped sample — is noticed.
  Rng r(0);
  EXPECT_EQ(r.next(), 0xe220a8397b1dcdafull);
}

TEST(Random, NormalHasUnitVarianceWithinSamplingError) {
  // 200k samples: the standard error of the mean is 1/sqrt(n) = 0.0022, of the variance
  // sqrt(2/n) = 0.0032; 5 standard errors keep this test from flaking while catching a bug.
  Rng r(7);
  const int n = 200000;
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    s += x;
    s2 += x * x;
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5 * 0.0022);
  EXPECT_NEAR(var, 1.0, 5 * 0.0032);
  double h = 0;
  for (int i = 0; i < n; ++i) h += hashed_normal(3, i);
  EXPECT_NEAR(h / n, 0.0, 5 * 0.0022);
}
