// The lid-driven cavity at Re 1000 on 256² against Ghia et al. (1982): centreline velocities
// within 0.02 m/s (the brief's tolerance; Ghia's Re-1000 table is itself second order on 129²,
// and its v minimum, −0.5155, differs from the spectral −0.5271 of Botella & Peyret 1998 by
// 0.012). Steady state: max|∂u/∂t| < 1e-5 m/s² (near t = 78 s; on 128², running on to 1e-7,
// t = 147 s, changes the maximum errors by 6e-5 m/s). Slow: about 3 minutes on one core.
#include <gtest/gtest.h>

#include "cavity.hpp"

TEST(CavitySlow, Re1000Grid256MatchesGhia) {
  const auto r = cavity_test::run(256, 1000.0, 1e-5, 300.0);
  std::printf("cavity Re 1000, 256²: max |u - Ghia| = %.4f, max |v - Ghia| = %.4f m/s; steady at t = %.2f s after %ld steps\n",
              r.u_error, r.v_error, r.time, r.steps);
  EXPECT_LT(r.change_rate, 1e-5) << "not steady by t = 300 s";
  EXPECT_LT(r.u_error, 0.02);
  EXPECT_LT(r.v_error, 0.02);
}
