// Long validations of the coupled step (label slow): the Stokes drag of a periodic array of
// spheres against Hasimoto, one sphere settling to its terminal velocity at low Reynolds number
// against Schiller–Naumann with the Haberman & Sayre wall correction, and a spinning sphere's
// torque against Stokes'. The settling sphere runs in the coupled loop (CoupledRun,
// coupled_run.hpp); the held spheres (the array, the spinning one) only advance the fluid
// (FluidCoupling, coupled_step.hpp). Each asserts the default imposition (the staircase,
// threshold 0.15) at 8 cells per diameter; other resolutions and rules are printed when asked:
//   IDEM_ARRAY_CELLS=4,8      IDEM_ARRAY_RULES=threshold,blend
//   IDEM_SETTLING_CELLS=4,8  IDEM_SETTLING_RULES=threshold,blend,interpolated  IDEM_SETTLING_VISCOSITY=1.539e-5
//   IDEM_SPIN_CELLS=4,8,16   IDEM_SPIN_RULES=threshold,blend   IDEM_FORCING_ITERATIONS=3
// Measured (issue 7, 1 thread; coupling.threshold in brackets where not the default):
//   array drag / Hasimoto  0.988 (4 cells/d), 1.001 (8); [½] 0.81, 0.906; [0.25] 0.967; [0.3] 0.948 (8)
//   settling U / U_ref     Re 0.1: +3.8 % (4), +2.4 % (8); [½] +30 % (4). Re 1: [½] +40 % (4), +26 % (8)
//                          Re 70 (ν = 1e-6, a duct 50 d tall, 0.5 s; against Schiller–Naumann
//                          with Di Felice's finite-Re wall factor 0.912, itself ±3 % or so):
//                          +3.5 % (8); [½] +10 % (8)
//   torque / Stokes        1.015 (4), 1.026 (8); [½] 0.65, 0.80, 0.90 (4, 8, 16); [0.25] 0.81, 0.94
// The threshold was calibrated on the array drag at 8 cells per diameter (coupled_step.hpp);
// every other figure is a check of it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "coupled_scene.hpp"
#include "idem/core/parallel.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/timer.hpp"
#include "idem/coupling/coupled_run.hpp"
#include "idem/coupling/coupled_step.hpp"
#include "idem/coupling/drag_laws.hpp"

using namespace idem;
using namespace idem::coupling;
using idem::test::kPi;
using idem::test::SphereInBox;

namespace {

// The references (Schiller–Naumann, Haberman–Sayre): idem/coupling/drag_laws.hpp.

// The defaults with imposition `rule` and IDEM_FORCING_ITERATIONS passes when set.
CouplingOptions options_for(Imposition rule) {
  CouplingOptions options;
  options.imposition = rule;
  if (const char* e = std::getenv("IDEM_FORCING_ITERATIONS")) options.forcing_iterations = std::atoi(e);
  return options;
}

struct Settling {
  double terminal = 0;      // m/s, mean over the second half of the run
  double drift = 0;         // relative change of the velocity over the last fifth
  double seconds_per_step = 0;
  long steps = 0;
  double dt = 0;
};

Settling settle(SphereInBox scene, double end_time, Imposition rule) {
  dem::System sys = scene.system();
  cfd::FluidOptions fluid = scene.fluid();
  fluid.viscous_scheme = "explicit";
  // The automatic steps: the DEM's, and the fluid's as the whole DEM steps within the coupled
  // stable step.
  CoupledRun run(sys, idem::test::wet_settings(fluid, options_for(rule), end_time));
  Settling out;
  std::vector<double> t, v;
  Timer timer;
  while (!run.done()) {
    const CoupledStepInfo info = run.step();
    out.dt = std::max(out.dt, info.dt);
    t.push_back(run.time());
    v.push_back(-sys.grains[0].velocity.z());
  }
  out.steps = static_cast<long>(v.size());
  out.seconds_per_step = timer.seconds() / out.steps;
  double sum = 0;
  int count = 0, at_80 = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (t[i] >= 0.5 * end_time) {
      sum += v[i];
      ++count;
    }
    if (t[i] <= 0.8 * end_time) at_80 = static_cast<int>(i);
  }
  out.terminal = sum / count;
  out.drift = (v.back() - v[at_80]) / v.back();
  const std::size_t every = std::getenv("IDEM_SETTLING_END") ? v.size() / 40 : v.size() / 10;
  for (std::size_t i = every; i < v.size(); i += every) std::printf("  t %.4f s  v %.5e m/s\n", t[i], v[i]);
  return out;
}

}  // namespace

// (c) One sphere (d = 1 mm, ρ_s/ρ_f = 1.5 as in the paper's Fig. 7) settling from rest in a
// closed box 8 d × 8 d × 16 d, with ν = 5.2e-5 m²/s so that Schiller–Naumann gives Re∞ = 0.098.
// Reference: Schiller–Naumann's unbounded terminal velocity U∞, divided by the wall factor K of
// Haberman & Sayre for a sphere on the axis of a tube, the tube taken with the box's cross-
// section area (D = 2L/√π, λ = 0.111, K = 1.299); a tube inscribed in the box (D = L) would give
// K = 1.350, and the square duct's own leading coefficient (1.90 λ against the tube's 2.105 λ)
// falls between, so the reference carries about ±2 % from the shape of the cross-section.
// Haberman & Sayre's factor is the Stokes one, hence the low Re: at Re∞ = 1 (ν = 1.539e-5,
// IDEM_SETTLING_VISCOSITY) the Oseen length ν/U is one diameter, the walls 4 d away lie beyond it
// and their effect weakens: measured, the same discretisation settles 8 % faster relative to this
// reference at Re 1 than at Re 0.1 (+40 % and +30 % with the half-solid staircase at 4 cells per
// diameter), so Re 1 is no test of the coupling against a Stokes wall factor. The end walls are
// 10 d and 5 d away; in a duct the Stokes disturbance dies out over about a width. The duct's
// slowest viscous mode decays in L²/(2π²ν) = 0.06 s; the velocity is steady to its ±1 % staircase
// flicker from 0.04 s on (measured), so the run lasts 0.2 s and U is the mean over its second half.
// Tolerance 5 % on U: the ±2 % of the reference, ~1 % of the correlation at this Re, and the
// ±1 % flicker of the staircase as faces enter and leave the grain.
// The fluid's diffusion is explicit: with Crank–Nicolson at diffusion numbers near 2 the implicit
// solve relaxes the imposed velocity within each stage, and the drag comes out low (a spinning
// sphere's torque falls from 0.80 to 0.68 of Stokes', coupled_step.hpp).
TEST(CoupledStepSlow, SettlingSphereReachesSchillerNaumannWithWallCorrection) {
  SphereInBox scene;
  scene.density_ratio = 1.5;
  scene.viscosity = 5.2e-5;  // Re∞ = 0.098 by Schiller–Naumann at d = 1 mm
  scene.box_diameters = {8, 8, 16};
  scene.centre_fraction = {0.5, 0.5, 0.7};
  double end_time = 0.2;
  if (const char* e = std::getenv("IDEM_SETTLING_END")) end_time = std::stod(e);
  if (const char* e = std::getenv("IDEM_SETTLING_HEIGHT")) {
    scene.box_diameters.z() = std::stod(e);
    scene.centre_fraction.z() = 1 - 4.8 / scene.box_diameters.z();
  }
  if (const char* e = std::getenv("IDEM_SETTLING_VISCOSITY")) scene.viscosity = std::stod(e);
  const double u_inf = schiller_naumann_terminal(scene.diameter, scene.density_ratio, scene.viscosity, 9.81);
  const double L = scene.box_diameters.x() * scene.diameter;
  const double k_equal_area = haberman_sayre(scene.diameter * std::sqrt(kPi) / (2 * L));
  const double k_inscribed = haberman_sayre(scene.diameter / L);
  const double expected = u_inf / k_equal_area;
  const char* rules = std::getenv("IDEM_SETTLING_RULES");  // e.g. "threshold,blend,interpolated"
  const char* resolutions = std::getenv("IDEM_SETTLING_CELLS");  // e.g. "4,8,16"
  std::vector<Imposition> rule_list;
  for (const std::string& r : split(rules ? rules : "threshold", ',')) rule_list.push_back(parse_imposition(r, "rules"));
  std::vector<double> cell_list;
  for (const std::string& c : split(resolutions ? resolutions : "8", ',')) cell_list.push_back(std::stod(c));
  for (double cells : cell_list) {
    for (Imposition rule : rule_list) {
      scene.cells_per_diameter = cells;
      Settling s;
      try {
        s = settle(scene, end_time, rule);
      } catch (const std::exception& e) {
        std::printf("[ figures  ] %2.0f cells/d %-12s: failed: %s\n", cells, imposition_name(rule), e.what());
        EXPECT_FALSE(cells == 8 && rule == Imposition::kThreshold) << e.what();
        continue;
      }
      std::printf("[ figures  ] %2.0f cells/d %-12s: U = %.5e m/s (drift over the last fifth %+.2e), expected %.5e "
                  "(U∞ %.5e, K %.4f; inscribed-tube K %.4f), relative error %+.3e; Re %.3f; %ld steps of %.2e s, "
                  "%.3f s per step\n",
                  cells, imposition_name(rule), s.terminal, s.drift, expected, u_inf, k_equal_area, k_inscribed,
                  s.terminal / expected - 1, s.terminal * scene.diameter / scene.viscosity, s.steps, s.dt,
                  s.seconds_per_step);
      std::fflush(stdout);
      if (cells == 8 && rule == Imposition::kThreshold) {
        EXPECT_NEAR(s.terminal / expected, 1.0, 0.05);
      }
    }
  }
}

namespace {

// The torque on a sphere spun at ω = Ω e (e oblique) and held in place, averaged over the last
// tenth of `end_time`, along e, in units of 8 π μ a³ Ω.
double spinning_torque(double cells, Imposition rule, double end_time, double* seconds_per_step) {
  SphereInBox scene;
  scene.cells_per_diameter = cells;
  scene.level_set_cells_per_radius = 16;
  dem::System sys = scene.system();
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 2) / 3;
  const double omega = 0.4;  // rad/s: Re = Ω a²/ν = 0.1
  sys.grains[0].set_angular_velocity(omega * axis);
  cfd::FluidOptions fluid = scene.fluid();
  fluid.viscous_scheme = "explicit";
  FluidCoupling coupled(sys, fluid, options_for(rule));
  const double a = scene.radius(), mu = scene.fluid_density * scene.viscosity;
  const double stokes = 8 * kPi * mu * a * a * a * omega;
  double sum = 0;
  int count = 0;
  Timer timer;
  long steps = 0;
  while (coupled.time() < end_time * (1 - 1e-9)) {
    coupled.advance_fluid(coupled.fluid().stable_time_step());  // held: the DEM never moves it
    ++steps;
    if (coupled.time() >= 0.9 * end_time) {
      sum += -coupled.loads()[0].total().torque.dot(axis) / stokes;
      ++count;
    }
  }
  if (seconds_per_step) *seconds_per_step = timer.seconds() / steps;
  return sum / count;
}

}  // namespace

// (d) A sphere spinning at Ω (Re = Ω a²/ν = 0.1) and held at the centre of a closed box 6 d wide:
// T = −8 π μ a³ Ω (Stokes). The box raises it by 1/(1 − (a/b)³), 0.1–0.5 % for b between the box's
// inscribed and circumscribed spheres; the unsteady approach to the steady torque decays as
// t^(−5/2) after the viscous time a²/ν = 0.25 s, and the run lasts 1.2 s (5 a²/ν). Tolerance 5 %
// at 8 cells per diameter.
TEST(CoupledStepSlow, SpinningSphereTorqueIsStokes) {
  const char* rules = std::getenv("IDEM_SPIN_RULES");
  const char* resolutions = std::getenv("IDEM_SPIN_CELLS");
  for (const std::string& c : split(resolutions ? resolutions : "8", ','))
    for (const std::string& r : split(rules ? rules : "threshold", ',')) {
      const double cells = std::stod(c);
      const Imposition rule = parse_imposition(r, "rules");
      double seconds = 0;
      const double torque = spinning_torque(cells, rule, 1.2, &seconds);
      std::printf("[ figures  ] %2.0f cells/d %-12s: T / (8 π μ a³ Ω) = %.4f (%.3f s per fluid step)\n", cells,
                  imposition_name(rule), torque, seconds);
      std::fflush(stdout);
      if (cells == 8 && rule == Imposition::kThreshold) {
        EXPECT_NEAR(torque, 1.0, 0.05);
      }
    }
}

namespace {

struct ArrayDrag {
  double k = 0;        // F / (6 π μ a ū)
  double reynolds = 0;  // ū d / ν
  double change = 0;    // (ū∞ − ū(T)) / ū∞: how far the extrapolation reaches
  long steps = 0;
};

// A sphere held at rest in a fully periodic cube of side `box` diameters, the fluid driven
// through it by a uniform body force a (a mean pressure gradient): at steady state the sphere
// takes the whole force, F = ρ_f a L³, and ū is the mean of u_z over the cell (the sphere's
// inside, held at rest, included: Hasimoto's and Sangani & Acrivos's superficial velocity).
ArrayDrag periodic_array_drag(double cells, double box, Imposition rule, double end_time) {
  SphereInBox scene;
  scene.cells_per_diameter = cells;
  scene.viscosity = 1e-5;
  scene.box_diameters = {box, box, box};
  scene.gravity = Eigen::Vector3d::Zero();
  dem::System sys = scene.system();
  cfd::FluidOptions fluid = scene.fluid();
  for (auto& b : fluid.boundaries) b.type = cfd::BoundaryType::kPeriodic;
  fluid.viscous_scheme = "explicit";
  const double L = box * scene.diameter, a = scene.radius(), mu = scene.fluid_density * scene.viscosity;
  const double target = 1e-3;  // m/s: Re = 0.1
  const double accel = 6 * kPi * mu * a * target * 1.2 / (scene.fluid_density * L * L * L);
  fluid.body_force = {0, 0, accel};
  FluidCoupling coupled(sys, fluid, options_for(rule));  // held: only the fluid advances
  auto mean_w = [&] {
    const cfd::Field& w = coupled.fluid().velocity(2);
    const auto& n = coupled.fluid().grid().cells;
    double s = 0;
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) s += w(i, j, k);
    return s / (static_cast<double>(n[0]) * n[1] * n[2]);
  };
  ArrayDrag out;
  double u1 = 0, u2 = 0;
  while (coupled.time() < end_time * (1 - 1e-9)) {
    coupled.advance_fluid(std::min(coupled.fluid().stable_time_step(), end_time / 200));
    ++out.steps;
    if (u1 == 0 && coupled.time() >= 0.5 * end_time * (1 - 1e-9)) u1 = mean_w();
    if (u2 == 0 && coupled.time() >= 0.75 * end_time * (1 - 1e-9)) u2 = mean_w();
  }
  const double u3 = mean_w();
  // The mean flow relaxes as e^(−t/τ), τ = ρ_f L³/(6πμaK) (seconds): Aitken's extrapolation.
  const double u = (u1 * u3 - u2 * u2) / (u1 + u3 - 2 * u2);
  out.k = scene.fluid_density * accel * L * L * L / (6 * kPi * mu * a * u);
  out.reynolds = u * scene.diameter / scene.viscosity;
  out.change = (u - u3) / u;
  return out;
}

}  // namespace

// (e) The Stokes drag of a simple cubic array of spheres (Hasimoto 1959; Sangani & Acrivos 1982
// give the series used here), solid fraction c = π/(6·8³) = 1.0e-3: F = 6πμaū K(c), K = 1.2140.
// One sphere held in a fully periodic cube 8 d wide, the fluid driven by a uniform body force
// at Re = ū d/ν ≈ 0.1, where inertia changes an array's drag by well under 1 %. ū relaxes as
// e^(−t/τ) with τ = ρ_f L³/(6πμaK) = 4.5 s, far longer than the run: Aitken's extrapolation of
// ū from t = 1, 1.5, 2 s gives its limit (the same to 1e-4 from 2, 3, 4 s). The series is exact
// to ~1e-6 at this c, so the tolerance, 3 %, is the discretisation's. This is the case the
// default threshold was calibrated on at 8 cells per diameter; 4 cells per diameter is a check.
TEST(CoupledStepSlow, PeriodicArrayDragIsHasimoto) {
  const double box = 8;
  const double c = kPi / 6 / (box * box * box), chi = std::cbrt(c);
  const double hasimoto = 1 / (1 - 1.7601 * chi + chi * chi * chi - 1.5593 * std::pow(chi, 6) + 3.9799 * std::pow(chi, 8));
  const char* rules = std::getenv("IDEM_ARRAY_RULES");
  const char* resolutions = std::getenv("IDEM_ARRAY_CELLS");
  const double end = std::getenv("IDEM_ARRAY_END") ? std::stod(std::getenv("IDEM_ARRAY_END")) : 2.0;
  for (const std::string& cs : split(resolutions ? resolutions : "4,8", ','))
    for (const std::string& r : split(rules ? rules : "threshold", ',')) {
      const double cells = std::stod(cs);
      const ArrayDrag d = periodic_array_drag(cells, box, parse_imposition(r, "rules"), end);
      std::printf("[ figures  ] %2.0f cells/d %-12s: F/(6πμaū) = %.4f, Hasimoto %.4f, ratio %.4f (Re %.3f, extrapolated "
                  "beyond ū(T) by %+.2e, %ld steps)\n",
                  cells, r.c_str(), d.k, hasimoto, d.k / hasimoto, d.reynolds, d.change, d.steps);
      std::fflush(stdout);
      if (r == "threshold" && (cells == 4 || cells == 8)) {
        EXPECT_NEAR(d.k / hasimoto, 1.0, 0.03) << cells << " cells per diameter";
      }
    }
}
