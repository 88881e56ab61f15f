// Displacements, runout, the connected-deposit rule and the energy units, on runs whose answers
// are known by construction.
#include <gtest/gtest.h>

#include <cmath>

#include "idem/analysis/measures.hpp"

using namespace idem;
using namespace idem::analysis;

namespace {
constexpr double kD = 1e-3;  // m

// A run of grains of diameter kD: frame 0 at x0, the last frame at x1 (y = 0; z given).
RunData two_frame_run(const std::vector<Vec3>& x0, const std::vector<Vec3>& x1) {
  RunData r;
  r.name = "synthetic";
  r.mean_diameter = kD;
  r.grain_mass.assign(x0.size(), 1e-6);
  r.grain_diameter.assign(x0.size(), kD);
  r.frame_time = {0.0, 0.5};
  r.position = x0;
  r.position.insert(r.position.end(), x1.begin(), x1.end());
  r.velocity.assign(r.position.size(), {0, 0, 0});
  r.angular_velocity = r.velocity;
  return r;
}
}  // namespace

TEST(Deposit, ContiguousGrainsFormOneDepositAndAFarGrainIsDetached) {
  // Five grains touching along x (centres 0.5d … 4.5d), then one 20 d ahead.
  std::vector<double> x{0.5, 1.5, 2.5, 3.5, 4.5, 25.0}, d(6, 1.0);
  const Deposit dep = connected_deposit(x, d, 0.5, 5.0);
  EXPECT_EQ(dep.grains.size(), 5u);
  EXPECT_EQ(dep.detached, 1u);
  EXPECT_DOUBLE_EQ(dep.front, 5.0);
}

TEST(Deposit, GapRuleIsInclusiveAtTheThreshold) {
  // Pile front at 2.0; the next grain's back is exactly 0.5 beyond it: in. Then 0.5000001: out.
  std::vector<double> x{0.5, 1.5, 3.0}, d(3, 1.0);
  EXPECT_EQ(connected_deposit(x, d, 0.5, 2.0).grains.size(), 3u);
  x[2] = 3.0000001;
  const Deposit out = connected_deposit(x, d, 0.5, 2.0);
  EXPECT_EQ(out.grains.size(), 2u);
  EXPECT_DOUBLE_EQ(out.front, 2.0);
}

TEST(Deposit, TheColumnFootprintCountsAsOccupied) {
  // A sparse column (gaps of 1.6 d between grains, as assemble-column lays them out) whose
  // initial front is 9: the four inside the footprint are in, and a grain 0.3 d past it joins.
  std::vector<double> x{0.5, 3.1, 5.7, 8.3, 9.8}, d(5, 1.0);
  const Deposit dep = connected_deposit(x, d, 0.5, 9.0);
  EXPECT_EQ(dep.grains.size(), 5u);
  EXPECT_DOUBLE_EQ(dep.front, 10.3);
  // Without the footprint (an edge at the back) the 1.6 d gaps split the same grains.
  EXPECT_EQ(connected_deposit(x, d, 0.5, 0.0).grains.size(), 1u);
}

TEST(Deposit, SortsByTheBackOfEachGrain) {
  // A big grain (centre 2.0, back 0.5) and a small one (centre 1.9, back 1.8) ahead of a pile
  // reaching 1.0: by centres the small one would come first and break the deposit (gap 0.8);
  // by backs the big one comes first, reaches 3.5, and the small one is inside it.
  std::vector<double> x{0.5, 1.9, 2.0}, d{1.0, 0.2, 3.0};
  const Deposit dep = connected_deposit(x, d, 0.1, 1.0);
  EXPECT_EQ(dep.grains.size(), 3u);
  EXPECT_DOUBLE_EQ(dep.front, 3.5);
}

TEST(Summary, DisplacementsAndRunoutComeOutExactly) {
  // Four grains; each moves by a known amount. x_disp = mean dx / d, z_disp = mean(z0 − z) / d.
  const std::vector<Vec3> x0{{0.5e-3, 0, 0.5e-3}, {0.5e-3, 0, 1.5e-3}, {1.5e-3, 0, 0.5e-3}, {1.5e-3, 0, 1.5e-3}};
  const std::vector<Vec3> x1{{0.5e-3, 0, 0.5e-3}, {1.5e-3, 0, 0.5e-3}, {2.5e-3, 0, 0.5e-3}, {3.5e-3, 0, 0.5e-3}};
  const RunData r = two_frame_run(x0, x1);
  const RunSummary s = summarize(r);
  EXPECT_NEAR(s.x_disp, (0.0 + 1.0 + 1.0 + 2.0) / 4, 1e-12);
  EXPECT_NEAR(s.z_disp, (0.0 + 1.0 + 0.0 + 1.0) / 4, 1e-12);
  // Initial front 2.0 d; final front 4.0 d.
  EXPECT_NEAR(s.edge, 2.0e-3, 1e-15);
  EXPECT_NEAR(s.front, 4.0e-3, 1e-15);
  EXPECT_NEAR(s.runout, 2.0, 1e-12);
  EXPECT_EQ(s.deposit_grains, 4u);
  EXPECT_EQ(s.detached_grains, 0u);
}

TEST(Summary, ALoneGrainFarAheadDoesNotSetTheRunout) {
  std::vector<Vec3> x0, x1;
  for (int i = 0; i < 10; ++i) {
    x0.push_back({(0.5 + i % 2) * kD, 0, (0.5 + i / 2) * kD});  // a column two wide, five high
    x1.push_back({(0.5 + i) * kD, 0, 0.5 * kD});               // spread into a row of ten
  }
  x1.back() = {40.0 * kD, 0, 0.5 * kD};  // but the last one bounced 30 d ahead
  const RunSummary s = summarize(two_frame_run(x0, x1));
  EXPECT_EQ(s.deposit_grains, 9u);
  EXPECT_EQ(s.detached_grains, 1u);
  EXPECT_NEAR(s.runout, 9.0 - 2.0, 1e-12);  // front of the ninth grain minus the column's front
  // A gap rule wide enough takes the lone grain in.
  DepositRule wide;
  wide.max_gap = 40;
  EXPECT_NEAR(summarize(two_frame_run(x0, x1), wide).runout, 40.5 - 2.0, 1e-12);
}

TEST(Summary, EachRunIsMeasuredInItsOwnDiameter) {
  const std::vector<Vec3> x0{{0.5e-3, 0, 0.5e-3}}, x1{{2.5e-3, 0, 0.5e-3}};
  RunData a = two_frame_run(x0, x1), b = a;
  b.mean_diameter = 2 * kD;
  EXPECT_NEAR(summarize(a).x_disp, 2.0, 1e-12);
  EXPECT_NEAR(summarize(b).x_disp, 1.0, 1e-12);
}

TEST(Summary, MovingGrainsAtTheLastFrameAreCounted) {
  RunData r = two_frame_run({{0.5e-3, 0, 0.5e-3}, {1.5e-3, 0, 0.5e-3}}, {{0.5e-3, 0, 0.5e-3}, {1.5e-3, 0, 0.5e-3}});
  r.velocity[3] = {0, 0, 2e-3};  // grain 1 at the last frame, faster than the default 1 mm/s
  EXPECT_EQ(summarize(r).moving_grains, 1u);
}

TEST(Energy, NormalisedByMeanMassGravityAndDiameter) {
  // E_x / (m g d) and t / sqrt(d / g), with m the mean grain mass.
  RunData r = two_frame_run({{0, 0, 0}, {0, 0, 0}}, {{0, 0, 0}, {0, 0, 0}});
  r.grain_mass = {1e-6, 3e-6};  // mean 2e-6 kg
  r.gravity = {0, 0, -10.0};
  r.mean_diameter = 1e-3;
  r.energy_time = {0.0, 0.01, 0.02};
  r.kinetic_energy_x = {0.0, 2e-8, 4e-8};  // J per grain
  r.kinetic_energy_z = {0.0, 1e-8, 6e-8};
  const EnergySeries e = normalised_energy(r);
  const double mgd = 2e-6 * 10.0 * 1e-3, t0 = std::sqrt(1e-3 / 10.0);
  ASSERT_EQ(e.t_star.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(e.t_star[k], r.energy_time[k] / t0, 1e-12);
    EXPECT_NEAR(e.ex_star[k], r.kinetic_energy_x[k] / mgd, 1e-12);
    EXPECT_NEAR(e.ez_star[k], r.kinetic_energy_z[k] / mgd, 1e-12);
  }
  EXPECT_NEAR(e.ex_star[2], 2.0, 1e-12);
  EXPECT_NEAR(e.ez_star[2], 3.0, 1e-12);
  const RunSummary s = summarize(r);
  EXPECT_NEAR(s.ex_max, 2.0, 1e-12);
  EXPECT_NEAR(s.t_ex_max, 0.02 / t0, 1e-12);
  EXPECT_NEAR(s.ez_max, 3.0, 1e-12);
}

TEST(Energy, NoGravityMeansNoUnits) {
  RunData r = two_frame_run({{0, 0, 0}}, {{0, 0, 0}});
  r.gravity = {0, 0, 0};
  r.energy_time = {0.0};
  r.kinetic_energy_x = r.kinetic_energy_z = {1.0};
  const EnergySeries e = normalised_energy(r);
  EXPECT_TRUE(std::isnan(e.t_star[0]) && std::isnan(e.ex_star[0]));
}

TEST(Decimate, KeepsAtMostTheRowsAskedWithTheLastSample) {
  EXPECT_EQ(decimate(0, 10).size(), 0u);
  EXPECT_EQ(decimate(5, 10), (std::vector<size_t>{0, 1, 2, 3, 4}));
  for (size_t n : {11u, 100u, 45001u, 45002u})
    for (size_t m : {2u, 3u, 10u, 1000u}) {
      const auto idx = decimate(n, m);
      EXPECT_LE(idx.size(), m) << n << " " << m;
      EXPECT_EQ(idx.front(), 0u);
      EXPECT_EQ(idx.back(), n - 1);
      // Evenly spaced but for the last step.
      for (size_t k = 2; k + 1 < idx.size(); ++k) EXPECT_EQ(idx[k] - idx[k - 1], idx[1] - idx[0]);
    }
}
