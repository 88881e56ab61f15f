// The lid-driven cavity at Re 100 on 128² against Ghia et al. (1982): centreline velocities
// within 0.01 m/s (lid speed 1 m/s). Ghia's own Re-100 table (129² multigrid, second order)
// differs from grid-converged solutions by up to about 0.008 (e.g. its v minimum −0.2453 at
// x = 0.80 against −0.2538 at 0.81), which sets the floor of this comparison; 0.01 is the
// brief's tolerance. Steady state: max|∂u/∂t| < 1e-5 m/s² (reached near t = 18 s; on 64²,
// running on to max|∂u/∂t| < 1e-8, t = 31 s, changes the maximum errors by 2e-5 m/s).
#include <gtest/gtest.h>

#include "cavity.hpp"

TEST(Cavity, Re100Grid128MatchesGhia) {
  const auto r = cavity_test::run(128, 100.0, 1e-5, 60.0);
  std::printf("cavity Re 100, 128²: max |u - Ghia| = %.4f, max |v - Ghia| = %.4f m/s; steady at t = %.2f s after %ld steps\n",
              r.u_error, r.v_error, r.time, r.steps);
  EXPECT_LT(r.change_rate, 1e-5) << "not steady by t = 60 s";
  EXPECT_LT(r.u_error, 0.01);
  EXPECT_LT(r.v_error, 0.01);
}
