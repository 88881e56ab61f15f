// The exact EDT against brute force: on random volumes the squared distances must agree
// exactly (they are sums of squared integers, exact in float below 2^24).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "idem/core/random.hpp"
#include "idem/image/edt.hpp"

using namespace idem;

namespace {
Array3<std::uint8_t> random_volume(size_t nz, size_t ny, size_t nx, double fill, std::uint64_t seed) {
  Array3<std::uint8_t> v(nz, ny, nx);
  Rng r(seed);
  for (auto& x : v.storage()) x = r.uniform() < fill ? 1 : 0;
  return v;
}

double brute(const Array3<std::uint8_t>& f, size_t z, size_t y, size_t x, const std::array<double, 3>& s) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < f.nz(); ++k)
    for (size_t j = 0; j < f.ny(); ++j)
      for (size_t i = 0; i < f.nx(); ++i)
        if (f(k, j, i)) {
          const double dz = (double(k) - z) * s[0], dy = (double(j) - y) * s[1], dx = (double(i) - x) * s[2];
          best = std::min(best, dz * dz + dy * dy + dx * dx);
        }
  return best;
}
}  // namespace

TEST(Edt, MatchesBruteForceExactlyOnRandomVolumes) {
  for (double fill : {0.002, 0.02, 0.2, 0.7}) {
    const auto f = random_volume(13, 17, 19, fill, static_cast<std::uint64_t>(fill * 1000));
    const auto d = image::squared_distance_to(f);
    for (size_t z = 0; z < f.nz(); ++z)
      for (size_t y = 0; y < f.ny(); ++y)
        for (size_t x = 0; x < f.nx(); ++x)
          ASSERT_EQ(d(z, y, x), static_cast<float>(brute(f, z, y, x, {1, 1, 1})))
              << "fill " << fill << " at " << z << "," << y << "," << x;
  }
}

TEST(Edt, AnisotropicSpacingMatchesBruteForce) {
  // Spacings that are exact binary fractions keep sums of squares exact in double; the result
  // is stored in float, so compare to float rounding (relative 6e-8).
  const std::array<double, 3> s = {2.5, 1.0, 0.75};
  const auto f = random_volume(9, 11, 15, 0.05, 99);
  const auto d = image::squared_distance_to(f, s);
  for (size_t z = 0; z < f.nz(); ++z)
    for (size_t y = 0; y < f.ny(); ++y)
      for (size_t x = 0; x < f.nx(); ++x) {
        const double b = brute(f, z, y, x, s);
        ASSERT_NEAR(d(z, y, x), b, 1e-6 * std::max(1.0, b));
      }
}

TEST(Edt, EmptyFeatureGivesInfinityAndLinesWithoutFeatures) {
  Array3<std::uint8_t> f(4, 5, 6, 0);
  const auto d = image::squared_distance_to(f);
  for (float v : d.storage()) EXPECT_TRUE(std::isinf(v));
  f(0, 0, 0) = 1;  // a single feature: every other line along x is empty at first
  const auto e = image::squared_distance_to(f);
  EXPECT_EQ(e(3, 4, 5), 9.0f + 16.0f + 25.0f);
}

TEST(Edt, SignedDistanceOfABallHasItsZeroLevelAtTheRadius) {
  // A digital ball of radius R voxels: φ at the centre is about -R (within a voxel), and
  // φ changes sign across the boundary.
  const int n = 41;
  const double R = 15;
  Array3<std::uint8_t> ball(n, n, n, 0);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double r = std::sqrt(double((z - 20) * (z - 20) + (y - 20) * (y - 20) + (x - 20) * (x - 20)));
        ball(z, y, x) = r <= R ? 1 : 0;
      }
  const auto phi = image::signed_distance(ball);
  EXPECT_NEAR(phi(20, 20, 20), -R, 1.0);
  EXPECT_LT(phi(20, 20, 20 + 15), 0.0f);
  EXPECT_GT(phi(20, 20, 20 + 16), 0.0f);
  EXPECT_NEAR(phi(20, 20, 40), 5.0, 1.0);
}
