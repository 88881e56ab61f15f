// The fluid solver against closed-form answers: plane Poiseuille flow, the Taylor–Green vortex,
// hydrostatics, mass conservation to round-off, and the failures that must stop a run
// (NumericalError) instead of writing garbage.
#include <gtest/gtest.h>

#include <cmath>

#include "idem/cfd/solver.hpp"
#include "idem/core/error.hpp"

using namespace idem;
using namespace idem::cfd;

namespace {

constexpr double kPi = 3.14159265358979323846;

void set_faces(FluidOptions& o, int axis, BoundaryType type) {
  o.boundaries[face_index(axis, 0)].type = type;
  o.boundaries[face_index(axis, 1)].type = type;
}

// A unit lid-driven cavity in x–z, one periodic cell in y; lid speed 1 m/s, ν = 1/re.
FluidOptions cavity(int n, double re) {
  FluidOptions o;
  o.density = 1.0;
  o.kinematic_viscosity = 1.0 / re;
  o.grid.cells = {n, 1, n};
  o.grid.lo = {0, 0, 0};
  o.grid.hi = {1, 1.0 / n, 1};
  set_faces(o, 1, BoundaryType::kPeriodic);
  o.boundaries[face_index(2, 1)].velocity = {1, 0, 0};
  return o;
}

void run_to(FluidSolver& s, double t_end) {
  while (s.time() < t_end - 1e-12) s.step(std::min(s.stable_time_step(), t_end - s.time()));
}

}  // namespace

// Plane Poiseuille flow between no-slip walls 1 m apart, driven by a uniform acceleration
// a = 8 m/s² along the periodic x (ν = 1 m²/s): u(z) = a z (H − z) / (2ν), u_max = 1 m/s.
// The second-order scheme with the quadratic wall closure is exact for a parabola, so only the
// transient (e^{−π² ν t/H²} = 1e-13 at t = 3 s) and round-off remain: the brief's 1e-6 relative
// tolerance leaves six orders of margin. Gravity along z (closed by walls) must change nothing
// but the pressure, which must be hydrostatic; the per-cell force density the coupling will
// use must balance the driving force (μΔu = −ρ a, ∇p' = 0).
TEST(FluidSolver, PlanePoiseuilleIsExact) {
  for (const char* viscous : {"explicit", "implicit"}) {
  SCOPED_TRACE(viscous);
  FluidOptions o;
  o.viscous_scheme = viscous;
  o.density = 2.0;
  o.kinematic_viscosity = 1.0;
  o.grid.cells = {4, 1, 16};
  o.grid.lo = {0, 0, 0};
  o.grid.hi = {1, 0.25, 1};
  set_faces(o, 0, BoundaryType::kPeriodic);
  set_faces(o, 1, BoundaryType::kPeriodic);
  o.body_force = {8.0, 0, 0};
  o.gravity = {0, 0, -9.81};
  FluidSolver s(o);
  run_to(s, 3.0);
  const Grid& g = s.grid();
  double err = 0;
  for (int k = 0; k < 16; ++k)
    for (int i = 0; i < 4; ++i) {
      const double z = g.cell_centre(i, 0, k)[2];
      const double exact = 8.0 * z * (1.0 - z) / 2.0;
      err = std::max(err, std::fabs(s.velocity(0)(i, 0, k) - exact));
      EXPECT_NEAR(s.velocity(2)(i, 0, k), 0.0, 1e-12);
    }
  RecordProperty("poiseuille_relative_error", std::to_string(err));
  std::printf("Poiseuille (%s diffusion): max|u - u_exact| / u_max = %.3e\n", viscous, err);
  EXPECT_LT(err, 1e-6);
  // Hydrostatic pressure, ρ g (z − z_top), up to the constant of the closed box.
  for (int k = 1; k < 16; ++k) {
    const double dz = g.cell_centre(0, 0, k)[2] - g.cell_centre(0, 0, 0)[2];
    EXPECT_NEAR(s.pressure(1, 0, k) - s.pressure(1, 0, 0), 2.0 * -9.81 * dz, 1e-9);
  }
  for (int k = 0; k < 16; ++k) {
    const auto f = s.force_density(2, 0, k);
    // −∇p is the hydrostatic ρ g along z; μΔu balances ρ a along x.
    EXPECT_NEAR(f[0], -2.0 * 8.0, 1e-6 * 16.0) << k;
    EXPECT_NEAR(f[2], 2.0 * 9.81, 1e-9) << k;
  }
  }
}

namespace {
// The 2D Taylor–Green vortex on [0, 2π]² (x–z), u = sin x cos z, w = −cos x sin z, decaying as
// e^{−2νt} (k = 1 along each axis: |k|² = 2, amplitude e^{−ν|k|²t}). Returns max|u − exact|
// over all faces at t = 1 s, relative to the exact amplitude, and the fitted amplitude ratio.
std::pair<double, double> taylor_green(int n, double nu) {
  FluidOptions o;
  o.kinematic_viscosity = nu;
  o.density = 1.0;
  o.grid.cells = {n, 1, n};
  o.grid.lo = {0, 0, 0};
  o.grid.hi = {2 * kPi, 2 * kPi / n, 2 * kPi};
  for (int a = 0; a < 3; ++a) set_faces(o, a, BoundaryType::kPeriodic);
  o.cfl = 0.1;  // RK3's time error ∝ Δt³ is then far below the spatial one
  FluidSolver s(o);
  s.set_velocity([](const std::array<double, 3>& x) {
    return std::array<double, 3>{std::sin(x[0]) * std::cos(x[2]), 0.0, -std::cos(x[0]) * std::sin(x[2])};
  });
  run_to(s, 1.0);
  const double decay = std::exp(-2.0 * nu * 1.0);
  const Grid& g = s.grid();
  double err = 0, num = 0, den = 0;
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i) {
      const auto xu = g.face_centre(0, i, 0, k), xw = g.face_centre(2, i, 0, k);
      const double su = std::sin(xu[0]) * std::cos(xu[2]), sw = -std::cos(xw[0]) * std::sin(xw[2]);
      err = std::max(err, std::fabs(s.velocity(0)(i, 0, k) - decay * su));
      err = std::max(err, std::fabs(s.velocity(2)(i, 0, k) - decay * sw));
      num += s.velocity(0)(i, 0, k) * su + s.velocity(2)(i, 0, k) * sw;
      den += su * su + sw * sw;
    }
  return {err / decay, (num / den) / decay};
}
}  // namespace

// Second order in space: the errors on 16², 32², 64² must fall by ≥ 2^1.8 per refinement
// (the brief's observed-order threshold; the scheme's formal order is 2).
TEST(FluidSolver, TaylorGreenSecondOrder) {
  const double nu = 0.05;
  double e[3], amp[3];
  const int n[3] = {16, 32, 64};
  for (int r = 0; r < 3; ++r) std::tie(e[r], amp[r]) = taylor_green(n[r], nu);
  const double p1 = std::log2(e[0] / e[1]), p2 = std::log2(e[1] / e[2]);
  std::printf("Taylor-Green: errors %.3e %.3e %.3e (16, 32, 64); orders %.3f %.3f; amplitude/exact - 1: %.2e %.2e %.2e\n",
              e[0], e[1], e[2], p1, p2, amp[0] - 1, amp[1] - 1, amp[2] - 1);
  EXPECT_GE(p1, 1.8);
  EXPECT_GE(p2, 1.8);
  // The amplitude itself decays as e^{−2νt}: within the same O(h²) (here 2e-3 on 16²).
  EXPECT_NEAR(amp[2], 1.0, 2e-4);
}

namespace {
// A Taylor–Green flow with a shear added (u += 0.3 sin 2z), so that advection does not vanish,
// on one 32² grid to t = 1 s with `steps` fixed steps; cell-centred velocities.
std::vector<double> sheared_taylor_green(int steps, const std::string& viscous) {
  FluidOptions o;
  o.kinematic_viscosity = 0.05;
  o.density = 1.0;
  o.grid.cells = {32, 1, 32};
  o.grid.hi = {2 * kPi, 2 * kPi / 32, 2 * kPi};
  for (int a = 0; a < 3; ++a) set_faces(o, a, BoundaryType::kPeriodic);
  o.viscous_scheme = viscous;
  FluidSolver s(o);
  s.set_velocity([](const std::array<double, 3>& x) {
    return std::array<double, 3>{std::sin(x[0]) * std::cos(x[2]) + 0.3 * std::sin(2 * x[2]), 0.0,
                                 -std::cos(x[0]) * std::sin(x[2])};
  });
  for (int n = 0; n < steps; ++n) s.step(1.0 / steps);
  std::vector<double> u;
  s.cell_velocities(u);
  return u;
}

// Max difference to a run with Δt/64 for Δt = 1/8, 1/16, 1/32 s, and the two observed orders.
std::array<double, 2> time_orders(const std::string& viscous) {
  const auto ref = sheared_taylor_green(512, viscous);
  double e[3];
  const int steps[3] = {8, 16, 32};
  for (int r = 0; r < 3; ++r) {
    const auto u = sheared_taylor_green(steps[r], viscous);
    e[r] = 0;
    for (std::size_t m = 0; m < u.size(); ++m) e[r] = std::max(e[r], std::fabs(u[m] - ref[m]));
  }
  std::printf("Taylor-Green in time (%s diffusion): errors %.3e %.3e %.3e (dt = 1/8, 1/16, 1/32 s); orders %.3f %.3f\n",
              viscous.c_str(), e[0], e[1], e[2], std::log2(e[0] / e[1]), std::log2(e[1] / e[2]));
  return {std::log2(e[0] / e[1]), std::log2(e[1] / e[2])};
}
}  // namespace

// The header's temporal orders, for fixed boundary data. Explicit diffusion: RK3 throughout,
// third order; ≥ 2.7 allows for the pre-asymptotic range at the largest step (Courant 1.3).
TEST(FluidSolver, ExplicitIsThirdOrderInTime) {
  const auto p = time_orders("explicit");
  EXPECT_GE(p[0], 2.7);
  EXPECT_GE(p[1], 2.7);
}

// Implicit (Crank–Nicolson, factorised) diffusion: second order; ≥ 1.8 as for space.
TEST(FluidSolver, ImplicitIsSecondOrderInTime) {
  const auto p = time_orders("implicit");
  EXPECT_GE(p[0], 1.8);
  EXPECT_GE(p[1], 1.8);
}

// In a quasi-2D run the velocity along the one-cell axis is a passive field: set non-zero, it
// must be advected and diffused (here v = sin x at rest otherwise: pure diffusion, e^{−νt}),
// not skipped as the identically zero component is. Tolerance: the O(h²) decay-rate error of
// the 3-point Laplacian, ν t h²/12 ≈ 1.3e-3 on 16 cells, doubled.
TEST(FluidSolver, PassiveComponentOnTheInactiveAxisEvolves) {
  FluidOptions o;
  o.kinematic_viscosity = 0.1;
  o.grid.cells = {16, 1, 16};
  o.grid.hi = {2 * kPi, 1.0, 2 * kPi};
  for (int a = 0; a < 3; ++a) set_faces(o, a, BoundaryType::kPeriodic);
  FluidSolver s(o);
  s.set_velocity([](const std::array<double, 3>& x) { return std::array<double, 3>{0.0, std::sin(x[0]), 0.0}; });
  run_to(s, 1.0);
  const double decay = std::exp(-0.1);
  for (int i = 0; i < 16; ++i) {
    const double x = s.grid().cell_centre(i, 0, 0)[0];
    EXPECT_NEAR(s.velocity(1)(i, 0, 3), decay * std::sin(x), 2.6e-3 * decay);
  }
}

namespace {
double relative_divergence(const FluidSolver& s, double u_ref) {
  const Grid& g = s.grid();
  const double h = std::min({g.spacing(0), g.spacing(1), g.spacing(2)});
  return s.max_divergence() / (u_ref / h);
}
}  // namespace

// ∇·u after every projection is round-off: relative to U/h, below 1e-10 (the brief's bound; a
// double-precision FFT solve leaves ~1e-15).
TEST(FluidSolver, DivergenceFreeWithWalls) {
  for (const char* viscous : {"explicit", "implicit"}) {
  FluidOptions o = cavity(32, 100);
  o.viscous_scheme = viscous;
  FluidSolver s(o);
  EXPECT_LT(relative_divergence(s, 1.0), 1e-10);
  double worst = 0;
  for (int n = 0; n < 50; ++n) {
    s.step(s.stable_time_step());
    worst = std::max(worst, relative_divergence(s, 1.0));
  }
  std::printf("walls (%s diffusion): max |div u| h / U over 50 steps = %.2e\n", viscous, worst);
  EXPECT_LT(worst, 1e-10);
  }
}

// A 3D channel with a periodic axis, an inflow wall, an outlet and a slip face, and a block of
// faces held at a prescribed velocity through the coupling's constraint hook (as grains will
// be): the projection after each stage must still leave no divergence.
TEST(FluidSolver, DivergenceFreeWithPeriodicOutletAndConstraint) {
  FluidOptions o;
  o.density = 1000;
  o.kinematic_viscosity = 1e-2;
  o.grid.cells = {16, 8, 8};
  o.grid.lo = {0, 0, 0};
  o.grid.hi = {2, 1, 1};
  o.boundaries[face_index(0, 0)].velocity = {1, 0, 0};  // inflow wall
  o.boundaries[face_index(0, 1)].type = BoundaryType::kOutlet;
  set_faces(o, 1, BoundaryType::kPeriodic);
  o.boundaries[face_index(2, 1)].type = BoundaryType::kSlip;
  o.initial_velocity = {1, 0, 0.2};
  FluidSolver s(o);
  int calls = 0;
  s.set_velocity_constraint([&](FluidSolver& f, double) {
    ++calls;
    for (int k = 3; k < 5; ++k)
      for (int j = 2; j < 6; ++j)
        for (int i = 6; i < 9; ++i) {
          f.velocity(0)(i, j, k) = 0.1;
          f.velocity(1)(i, j, k) = -0.2;
          f.velocity(2)(i, j, k) = 0.3;
        }
  });
  EXPECT_LT(relative_divergence(s, 1.0), 1e-10);
  double worst = 0;
  for (int n = 0; n < 30; ++n) {
    s.step(s.stable_time_step());
    worst = std::max(worst, relative_divergence(s, 1.0));
  }
  std::printf("periodic + outlet + constraint: max |div u| h / U over 30 steps = %.2e\n", worst);
  EXPECT_EQ(calls, 90);  // once per stage
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT(s.velocity(0)(16, 4, 4), 0.5);  // fluid leaves through the outlet
}

// A fixed time step far beyond the advective limit stops at once with the step, the time,
// the Courant number and the likely cause.
TEST(FluidSolver, HugeTimeStepIsANumericalError) {
  FluidSolver s(cavity(16, 100));
  try {
    s.step(1.0);
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("at step 0 (t = 0 s)"), std::string::npos) << m;
    EXPECT_NE(m.find("Courant number 16"), std::string::npos) << m;
    EXPECT_NE(m.find("Likely cause"), std::string::npos) << m;
    EXPECT_NE(m.find("simulate.time_step: auto"), std::string::npos) << m;
  }
}

// A step twice the viscous limit passes the Courant check but grows; the run must stop with a
// NumericalError naming the viscous limit, never return a non-finite field.
TEST(FluidSolver, ViscousInstabilityIsANumericalError) {
  FluidOptions o = cavity(16, 1);
  o.viscous_scheme = "explicit";
  FluidSolver s(o);
  const double dt = 2.0 * 0.544 / (1.0 * 2.0 * 256.0);
  try {
    for (int n = 0; n < 5000; ++n) s.step(dt);
    FAIL() << "no error after 5000 unstable steps";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("viscous stability limit"), std::string::npos) << m;
  }
}

// Same thread count, same bits; and the CG pressure solver gives the FFT's flow.
TEST(FluidSolver, DeterministicAndSolverIndependent) {
  FluidSolver a(cavity(32, 100)), b(cavity(32, 100));
  FluidOptions oc = cavity(32, 100);
  oc.pressure_solver = "cg";
  oc.cg_tolerance = 1e-13;
  FluidSolver c(oc);
  for (int n = 0; n < 40; ++n) {
    const double dt = a.stable_time_step();
    a.step(dt);
    b.step(dt);
    c.step(dt);
  }
  double diff_cg = 0;
  for (int comp = 0; comp < 3; ++comp)
    for (std::size_t m = 0; m < a.velocity(comp).size(); ++m) {
      ASSERT_EQ(a.velocity(comp)[m], b.velocity(comp)[m]);
      diff_cg = std::max(diff_cg, std::fabs(a.velocity(comp)[m] - c.velocity(comp)[m]));
    }
  EXPECT_LT(diff_cg, 1e-9);
}
