// x_disp = β e^{α S} by nonlinear least squares: exact data give α and β back to rounding,
// noisy data within their statistical error, and too little data says why instead of a number.
#include <gtest/gtest.h>

#include <cmath>

#include "idem/analysis/fit.hpp"
#include "idem/core/random.hpp"

using namespace idem;
using analysis::fit_exponential;

namespace {
// The paper's fits (§3, fig. 11 c-d): dry and wet.
constexpr double kDryAlpha = 7.0649, kDryBeta = 0.0117, kWetAlpha = 2.6209, kWetBeta = 0.5968;

std::vector<double> sphericities(int n, double lo = 0.6, double hi = 1.0) {
  std::vector<double> s;
  for (int i = 0; i < n; ++i) s.push_back(lo + (hi - lo) * i / (n - 1));
  return s;
}

double sum_sq(const std::vector<double>& s, const std::vector<double>& x, double a, double b) {
  double c = 0;
  for (size_t i = 0; i < s.size(); ++i) c += std::pow(b * std::exp(a * s[i]) - x[i], 2);
  return c;
}
}  // namespace

TEST(ExponentialFit, RecoversThePapersCoefficientsFromExactData) {
  for (auto [alpha, beta] : {std::pair{kDryAlpha, kDryBeta}, std::pair{kWetAlpha, kWetBeta}}) {
    const auto s = sphericities(20);
    std::vector<double> x;
    for (double v : s) x.push_back(beta * std::exp(alpha * v));
    const auto f = fit_exponential(s, x);
    ASSERT_TRUE(f.ok) << f.why;
    EXPECT_NEAR(f.alpha, alpha, 1e-9);
    EXPECT_NEAR(f.beta, beta, 1e-9 * beta);
    EXPECT_NEAR(f.r2, 1.0, 1e-12);
    EXPECT_EQ(f.points, 20u);
  }
}

TEST(ExponentialFit, TwoPointsAreInterpolatedExactly) {
  const std::vector<double> s{0.79, 1.0}, x{0.02, 0.04};
  const auto f = fit_exponential(s, x);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.alpha, std::log(2.0) / 0.21, 1e-9);
  EXPECT_NEAR(f.beta * std::exp(f.alpha * 0.79), 0.02, 1e-12);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
}

// 20 runs, 3 % multiplicative Gaussian noise (seeded). The standard error of α is about
// σ / (std(S) √n) = 0.03 / (0.121 · 4.47) ≈ 0.055; the tolerances are about 4σ: ±0.25 on α and
// ±20 % on β (β's error is about mean(S)·σ_α ≈ 5 % in relative terms, plus the correlation).
TEST(ExponentialFit, NoisyDataWithinTheStatisticalError) {
  Rng rng(20240611);
  for (int trial = 0; trial < 5; ++trial) {
    const auto s = sphericities(20);
    std::vector<double> x;
    for (double v : s) x.push_back(kDryBeta * std::exp(kDryAlpha * v) * (1 + 0.03 * rng.normal()));
    const auto f = fit_exponential(s, x);
    ASSERT_TRUE(f.ok) << f.why;
    EXPECT_NEAR(f.alpha, kDryAlpha, 0.25) << "trial " << trial;
    EXPECT_NEAR(f.beta, kDryBeta, 0.2 * kDryBeta) << "trial " << trial;
    EXPECT_GT(f.r2, 0.98);
    // Least squares on x: no worse on x than the log-linear start it began from.
    EXPECT_LE(sum_sq(s, x, f.alpha, f.beta), sum_sq(s, x, f.alpha_log, f.beta_log) * (1 + 1e-12));
  }
}

TEST(ExponentialFit, UsesNonPositivePointsButNeedsTwoPositiveOnes) {
  // One negative displacement (a short run where a column rocked back) is fitted too.
  const std::vector<double> s{0.7, 0.8, 0.9, 1.0}, x{-0.01, 0.05, 0.12, 0.3};
  const auto f = fit_exponential(s, x);
  ASSERT_TRUE(f.ok);
  EXPECT_EQ(f.points, 4u);
  EXPECT_TRUE(std::isfinite(f.alpha) && std::isfinite(f.beta) && f.r2 > 0.9);

  const auto one = fit_exponential({0.7, 0.9}, {0.1, -0.2});
  EXPECT_FALSE(one.ok);
  EXPECT_TRUE(std::isnan(one.alpha) && std::isnan(one.beta) && std::isnan(one.r2));
  EXPECT_NE(one.why.find("at least 2 runs with x_disp > 0"), std::string::npos) << one.why;

  const auto none = fit_exponential({}, {});
  EXPECT_FALSE(none.ok);
}

TEST(ExponentialFit, SameSphericityEverywhereIsUndetermined) {
  const auto f = fit_exponential({0.9, 0.9, 0.9}, {0.1, 0.2, 0.3});
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.why.find("same sphericity"), std::string::npos) << f.why;
}

TEST(ExponentialFit, UnknownSphericityIsLeftOut) {
  const double nan = std::nan("");
  const std::vector<double> s{0.6, nan, 0.8, 1.0}, x{kDryBeta * std::exp(kDryAlpha * 0.6), 5.0,
                                                    kDryBeta * std::exp(kDryAlpha * 0.8),
                                                    kDryBeta * std::exp(kDryAlpha * 1.0)};
  const auto f = fit_exponential(s, x);
  ASSERT_TRUE(f.ok);
  EXPECT_EQ(f.points, 3u);
  EXPECT_NEAR(f.alpha, kDryAlpha, 1e-9);
}

TEST(Spearman, RanksWithTiesAsScipy) {
  // Closed-form cases: a monotone map gives ±1 exactly; two swapped neighbours in six give
  // 1 − 6·Σd²/(n(n²−1)) = 1 − 36/210 = 0.828571...; with ties, the mean-rank Pearson value
  // scipy.stats.spearmanr gives (35/38 = 0.921052... for the pairs below). Round-off only: 1e-12.
  EXPECT_NEAR(analysis::spearman({0.8, 0.9, 1.0, 0.95}, {3.0, 4.0, 9.0, 5.0}), 1.0, 1e-12);
  EXPECT_NEAR(analysis::spearman({1, 2, 3}, {3, 2, 1}), -1.0, 1e-12);
  EXPECT_NEAR(analysis::spearman({1, 2, 3, 4, 5, 6}, {2, 1, 4, 3, 6, 5}), 1.0 - 36.0 / 210.0, 1e-12);
  EXPECT_NEAR(analysis::spearman({1, 2, 2, 3, 5}, {5, 6, 7, 7, 9}), 35.0 / 38.0, 1e-12);
  EXPECT_TRUE(std::isnan(analysis::spearman({1, 1, 1}, {1, 2, 3})));
  EXPECT_TRUE(std::isnan(analysis::spearman({1, analysis::kNaN}, {1, 2})));
}
