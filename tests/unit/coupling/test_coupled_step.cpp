// The coupled CFD-iDEM step: the fluid half (FluidCoupling, coupled_step.hpp) as the coupled loop
// (CoupledRun, coupled_run.hpp) steps it with the DEM. Buoyancy and added mass of one sphere
// against closed forms, the load's decomposition, the fluid step as whole DEM steps, the
// `coupling` options and the self-checks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "coupled_scene.hpp"
#include "idem/core/error.hpp"
#include "idem/core/parallel.hpp"
#include "idem/coupling/coupled_run.hpp"
#include "idem/coupling/coupled_step.hpp"
#include "idem/io/config.hpp"

using namespace idem;
using namespace idem::coupling;
using idem::test::kPi;
using idem::test::fixed_fluid_step;
using idem::test::SphereInBox;
using idem::test::wet_settings;

// (a) A neutrally buoyant sphere (ρ_s = ρ_f) at rest in a closed box of fluid at rest. The
// fluid never sees the hydrostatic pressure (the solver splits it off), so it stays at rest to the
// last bit and the exchange and inertia terms are exactly zero; the buoyancy −(ρ_f V) g is the
// same product as the weight (ρ_s V) g, so the net force is exactly zero. The bound, 1e-12 d
// after 40 steps, is round-off with room to spare; it is far below what a buoyancy from the
// discrete volume would give. That is measured here as well: eq. 33 on the same coverage
// (stress_loads, hydrostatic pressure included) gives ρ_f g V_coverage, and the residual weight
// (V − V_coverage) ρ_f g would move the sphere by ½ (residual/m) t² over the same time.
TEST(CoupledStep, NeutrallyBuoyantSphereStaysPut) {
  SphereInBox scene;
  scene.density_ratio = 1.0;
  dem::System sys = scene.system();
  const Eigen::Vector3d x0 = sys.grains[0].position;
  CoupledRun run(sys, wet_settings(scene.fluid(), CouplingOptions{}, 1.0));  // 1 s: beyond the 40 steps
  const int steps = 40;
  double t = 0, dt = 0;
  for (int n = 0; n < steps; ++n) {
    dt = run.step().dt;  // the automatic step: whole DEM steps within the coupled stable step
    t += dt;
  }
  const FluidCoupling& coupled = run.coupling();
  const double moved = (sys.grains[0].position - x0).norm();
  const double speed = sys.grains[0].velocity.norm();
  const double fluid_speed = coupled.fluid().max_velocity();

  const HydrodynamicLoad eq33 = stress_loads(coupled.coverage(), sys, coupled.fluid())[0];
  const double residual = (eq33.force + sys.grains[0].mass * sys.gravity).norm();
  const double eq33_drift = 0.5 * residual / sys.grains[0].mass * t * t;
  std::printf("[ figures  ] %d steps of %.3e s: displacement %.3e m, speed %.3e m/s, max fluid speed %.3e m/s; "
              "eq. 33 buoyancy would leave %.3e N (%.2e of the weight) and drift %.3e m (%.2e d)\n",
              steps, dt, moved, speed, fluid_speed, residual, residual / (sys.grains[0].mass * 9.81), eq33_drift,
              eq33_drift / scene.diameter);
  EXPECT_LT(moved, 1e-12 * scene.diameter);
  EXPECT_LT(speed, 1e-12 * scene.diameter / t);
  EXPECT_GT(eq33_drift, 1e3 * 1e-12 * scene.diameter);  // the bound tells the two buoyancies apart
  EXPECT_EQ(coupled.step_count(), steps);
  EXPECT_EQ(run.fluid_steps(), steps);
  EXPECT_NEAR(coupled.time(), t, 1e-12 * t);
  EXPECT_NEAR(run.time(), t, 1e-12 * t);  // the grains' clock keeps the fluid's
}

// (b) A sphere denser than the fluid, released from rest, starts with the acceleration of an
// ideal fluid's added mass: (m + C_m ρ_f V) dv/dt = (m − ρ_f V) g, C_m = 1/2, i.e.
//   a = (1 − ρ_f/ρ_s) g / (1 + C_m ρ_f/ρ_s).
// Viscosity enters later: the Stokes layer √(ν t) is 6 µm at t = 4e-5 s, a twentieth of a cell,
// and the discrete viscous impulse into the first cell is ~6 ν t/(h a) ≈ 0.4 % of the added
// mass's. The box's walls, 3 d from the centre, raise C_m by ~1 % (a sphere in a concentric
// sphere of radius b: C_m = ½ (1 + 2 (a/b)³)/(1 − (a/b)³)), 0.2 % on the acceleration. The
// explicit coupling applies the added mass one step late; the transient decays as
// (−C_m ρ_f/ρ_s)^n, below 1e-3 after 8 steps even at ρ_s/ρ_f = 1.1 (0.45^8 = 2e-3 of the first
// step's 10 % excess), so a is measured as the mean acceleration over steps 8 … 20.
// The discrete body is the staircase of MAC faces at least 0.15 solid (Imposition::kThreshold,
// coupling.threshold), which reaches a little past the surface; the shell's own added mass is
// subtracted (coupling.subtract_shell_added_mass), and CoupledStep.AddedMassConvergesWithResolution
// measures C_m = 0.66, 0.57, 0.54 at 4, 8, 16 cells per diameter (without the subtraction 0.93,
// 0.70, 0.60, an error of 1.5–1.7 h/d; with threshold ½: 0.62, 0.56, 0.54). At 8 cells per
// diameter that is −2.1 % on a at ρ_s/ρ_f = 2.5, −3.2 % at 1.5 and −3.9 % at 1.1. What this test
// asserts, at every ratio, is that the added mass is there and of its size within the
// staircase's first-order error, |C_m − ½| < 2 h/d (0.25 here), which tells C_m = ½ from no added
// mass (C_m = 0) and from the lagged exchange without the internal-fluid term (C_m + 1), and that
// the explicit scheme is stable (the last steps' acceleration is the window's). That C_m tends
// to ½ is the next test's.
TEST(CoupledStep, DenseSphereStartsWithTheAddedMassAcceleration) {
  for (double ratio : {2.5, 1.5, 1.1}) {
    SphereInBox scene;
    scene.density_ratio = ratio;
    dem::System sys = scene.system();
    const double dt = 2e-6;  // the fluid step: whole DEM steps within the DEM's automatic one
    CoupledRun run(sys, fixed_fluid_step(sys, scene.fluid(), CouplingOptions{}, dt, 20 * dt));
    std::vector<double> v;
    v.push_back(sys.grains[0].velocity.z());
    for (int n = 0; n < 20; ++n) {
      run.step();
      v.push_back(sys.grains[0].velocity.z());
    }
    const double measured = (v[20] - v[8]) / (12 * dt);
    const double r = 1.0 / ratio;
    const double expected = -(1 - r) * 9.81 / (1 + 0.5 * r);
    const double added_mass = ((1 - r) * 9.81 / -measured - 1) / r;
    const Eigen::Vector3d& lateral = sys.grains[0].velocity;
    std::printf("[ figures  ] ρ_s/ρ_f = %.2f: a = %.5f m/s² (first step %.5f), expected %.5f, relative error %+.3e "
                "(C_m %.4f); without added mass %.5f; |v_xy|/|v_z| = %.1e\n",
                ratio, measured, v[1] / dt, expected, measured / expected - 1, added_mass, -(1 - r) * 9.81,
                std::hypot(lateral.x(), lateral.y()) / std::abs(lateral.z()));
    // Stable: the last steps' accelerations agree with the window's mean.
    EXPECT_NEAR((v[20] - v[19]) / dt / measured, 1.0, 0.01) << "density ratio " << ratio;
    EXPECT_NEAR(added_mass, 0.5, 2.0 / scene.cells_per_diameter) << "density ratio " << ratio;
    EXPECT_LT(std::hypot(lateral.x(), lateral.y()), 0.01 * std::abs(lateral.z()));
  }
}

// The added-mass coefficient of the staircase sphere converges to ½ with the fluid resolution:
// C_m inferred from the initial acceleration (as above, ρ_s/ρ_f = 2.5, level set at 16 cells per
// radius so that the grain itself is the same) comes closer to the box's 0.507 at every doubling.
// The staircase error is first order in h/d; the asserted contraction, below 0.75 per doubling,
// leaves room for its irregularity (the faces inside the surface change with the placement).
TEST(CoupledStep, AddedMassConvergesWithResolution) {
  std::vector<double> error;
  for (double cells : {4.0, 8.0, 16.0}) {
    SphereInBox scene;
    scene.density_ratio = 2.5;
    scene.cells_per_diameter = cells;
    scene.level_set_cells_per_radius = 16;
    dem::System sys = scene.system();
    const double dt = 2e-6;
    CoupledRun run(sys, fixed_fluid_step(sys, scene.fluid(), CouplingOptions{}, dt, 20 * dt));
    double v8 = 0;
    for (int n = 0; n < 20; ++n) {
      run.step();
      if (n == 7) v8 = sys.grains[0].velocity.z();
    }
    const double a = (sys.grains[0].velocity.z() - v8) / (12 * dt);
    const double r = 0.4, added_mass = ((1 - r) * 9.81 / -a - 1) / r;
    const double box = 0.5 * (1 + 2.0 / 216) / (1 - 1.0 / 216);
    error.push_back(added_mass - box);
    std::printf("[ figures  ] %2.0f cells per diameter: C_m = %.4f (sphere in the box: %.4f)\n", cells, added_mass, box);
  }
  EXPECT_GT(error[0], 0);
  EXPECT_LT(std::abs(error[1]), 0.75 * std::abs(error[0]));
  EXPECT_LT(std::abs(error[2]), 0.75 * std::abs(error[1]));
}

// A sphere resting on a DEM floor (a wall at the fluid box's bottom) in fluid at rest: the DEM
// takes its own steps through each (automatic) fluid step with the buoyancy held, and the
// contact carries the buoyant weight (m − ρ_f V) g. Started at the overlap where one node's
// spring k_n δ balances it, with the paper's damping, the sphere stays within 1e-3 of a cell of
// where it was over 20 fluid steps (the fluid step is ~2000 DEM steps), and the DEM's total force
// on it (contact, gravity and the held hydrodynamic load) is below 1e-3 of the buoyant weight.
TEST(CoupledStep, SphereOnTheFloorRestsOnItsContact) {
  SphereInBox scene;
  scene.density_ratio = 2.5;
  dem::System sys = scene.system();
  sys.material.global_damping = 20;
  dem::Wall floor;
  floor.point = Eigen::Vector3d::Zero();
  floor.normal = Eigen::Vector3d::UnitZ();
  sys.walls.push_back(floor);
  const double buoyant = (sys.grains[0].mass - 1000.0 * sys.shapes[0].volume) * 9.81;
  const double overlap = buoyant / sys.material.normal_stiffness;
  sys.grains[0].orientation = Eigen::Quaterniond::Identity();  // the pole node points down
  sys.grains[0].position.z() = scene.radius() - overlap;
  sys.grains[0].update_derived();
  const Eigen::Vector3d x0 = sys.grains[0].position;
  CoupledRun run(sys, wet_settings(scene.fluid(), CouplingOptions{}, 1.0));  // 1 s: beyond the 20 steps
  const FluidCoupling& coupled = run.coupling();
  CoupledStepInfo info;
  double coverage_s = 0, fluid_s = 0, dem_s = 0;
  for (int n = 0; n < 20; ++n) {
    info = run.step();
    coverage_s += info.seconds_coverage;
    fluid_s += info.seconds_fluid;
    dem_s += info.seconds_dem;
  }
  std::printf("[ figures  ] wall time per coupled step, one sphere, %d³ cells (8 per d), 1 thread: coverage %.2f ms, "
              "fluid %.2f ms, DEM %.2f ms (%d DEM steps)\n",
              coupled.fluid().grid().cells[0], 1e3 * coverage_s / 20, 1e3 * fluid_s / 20, 1e3 * dem_s / 20,
              info.dem_substeps);
  dem::Engine& engine = run.runner().engine();
  engine.compute_forces(info.dem_dt);
  const double moved = (sys.grains[0].position - x0).norm();
  const double net = engine.forces()[0].norm();
  std::printf("[ figures  ] %d DEM steps of %.3e s per fluid step of %.3e s; moved %.3e m (%.2e h); net force "
              "%.3e N (%.2e of the buoyant weight); hydrodynamic load %.6e N (−ρ_f V g: %.6e N)\n",
              info.dem_substeps, info.dem_dt, info.dt, moved, moved / scene.h(), net, net / buoyant,
              coupled.loads()[0].total().force.z(), 1000.0 * sys.shapes[0].volume * 9.81);
  EXPECT_GT(info.dem_substeps, 10);
  EXPECT_EQ(info.dem_dt, run.dem_time_step());
  EXPECT_LT(moved, 1e-3 * scene.h());
  EXPECT_LT(net, 1e-3 * buoyant);
}

// The load's parts: the buoyancy is exactly −ρ_f V g (V the shape's volume), the total is the sum
// of the three parts and is what the grain carries as its external force; the inertia term is
// zero when disabled. The fluid step is whole DEM steps of the DEM's automatic step (simulate.
// safety × the critical one): as many as fit in the caller's bound on it, or, without one, in the
// coupled stable step.
TEST(CoupledStep, LoadIsTheSumOfItsPartsAndTheDemSubCycles) {
  SphereInBox scene;
  dem::System sys = scene.system();
  sys.grains[0].velocity = Eigen::Vector3d(0.002, -0.001, -0.003);
  sys.grains[0].set_angular_velocity(Eigen::Vector3d(3, -2, 1));
  using Inertia = CouplingOptions::InternalInertia;
  for (Inertia inertia : {Inertia::kRigid, Inertia::kFluid, Inertia::kOff}) {
    dem::System s = sys;
    CouplingOptions o;
    o.internal_inertia = inertia;
    CoupledRun run(s, wet_settings(scene.fluid(), o, 1.0));
    const double dt = 2e-5;
    CoupledStepInfo info;
    for (int n = 0; n < 3; ++n) info = run.step(dt);
    const GrainLoad& load = run.coupling().loads()[0];
    const Eigen::Vector3d buoyancy = -(1000.0 * s.shapes[0].volume) * s.gravity;
    EXPECT_EQ(load.buoyancy.force, buoyancy);
    EXPECT_EQ(load.buoyancy.torque, Eigen::Vector3d::Zero());
    EXPECT_EQ(s.grains[0].external_force, load.total().force);
    EXPECT_EQ(s.grains[0].external_torque, load.total().torque);
    EXPECT_EQ(load.total().force, load.exchange.force + load.inertia.force + load.buoyancy.force);
    if (inertia == Inertia::kOff) {
      EXPECT_EQ(load.inertia.force, Eigen::Vector3d::Zero());
    } else {
      EXPECT_GT(load.inertia.force.norm(), 0.0);
    }
    EXPECT_GT(load.exchange.force.norm(), 0.0);
    EXPECT_GT(load.exchange.torque.norm(), 0.0);
    const double dem_dt = run.dem_time_step();
    EXPECT_EQ(dem_dt, dem::DemSettings{}.safety * run.dem_critical_step());
    EXPECT_EQ(info.dem_dt, dem_dt);
    EXPECT_EQ(info.dem_substeps, static_cast<int>(std::floor(dt / dem_dt)));
    EXPECT_EQ(info.dt, info.dem_substeps * dem_dt);
    EXPECT_GT(info.covered_cells, 200u);
    const double stable = run.coupling().stable_time_step();
    info = run.step();
    EXPECT_EQ(info.dem_substeps, static_cast<int>(std::floor(stable / dem_dt)));
    EXPECT_GT(info.dem_substeps, 10);
    EXPECT_NEAR(run.time(), run.coupling().time(), 1e-12 * run.time());  // the two clocks agree
  }
}

// The `coupling` section: every key read with its range, a misspelt key reported, bad values
// refused with the key; cells_per_diameter replaces scene.fluid.cells.
TEST(CoupledStep, OptionsReadFromTheCouplingSection) {
  auto read = [](const std::string& yaml) {
    config::Document doc;
    doc.merge_text(yaml, "run.yaml");
    auto root = doc.root();
    CouplingOptions o;
    o.read(root);
    doc.check_unused();
    o.check();
    return o;
  };
  auto error = [&](const std::string& yaml) -> std::string {
    try {
      read(yaml);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "(no error)";
  };
  const CouplingOptions o = read(R"(coupling:
  cells_per_diameter: 8
  dem_substeps: 40
  imposition: blend
  forcing_iterations: 2
  internal_inertia: fluid
  grain_courant: 0.25
  response_fraction: 0.05
  grain_courant_limit: 2
  min_density_ratio: 1.2
  max_load_ratio: 100
  solid_fraction: {subdivisions: 6, rule: level_set_weighted, seed_from_nodes: false, skip_uniform_cells: false}
)");
  ASSERT_TRUE(o.cells_per_diameter);
  EXPECT_EQ(*o.cells_per_diameter, 8);
  ASSERT_TRUE(o.dem_substeps);
  EXPECT_EQ(*o.dem_substeps, 40);
  EXPECT_EQ(o.imposition, Imposition::kBlend);
  EXPECT_EQ(o.forcing_iterations, 2);
  EXPECT_EQ(o.internal_inertia, CouplingOptions::InternalInertia::kFluid);
  EXPECT_EQ(o.grain_courant, 0.25);
  EXPECT_EQ(o.response_fraction, 0.05);
  EXPECT_EQ(o.grain_courant_limit, 2);
  EXPECT_EQ(o.min_density_ratio, 1.2);
  EXPECT_EQ(o.max_load_ratio, 100);
  EXPECT_EQ(o.solid_fraction.subdivisions, 6);
  EXPECT_EQ(o.solid_fraction.rule, CornerRule::kLevelSetWeighted);
  EXPECT_FALSE(o.solid_fraction.seed_from_nodes);
  EXPECT_FALSE(o.solid_fraction.skip_uniform_cells);
  const CouplingOptions d = read("coupling: {dem_substeps: auto, cells_per_diameter: auto}\n");
  EXPECT_FALSE(d.dem_substeps);
  EXPECT_FALSE(d.cells_per_diameter);
  EXPECT_EQ(d.imposition, Imposition::kThreshold);

  EXPECT_NE(error("coupling: {dem_substep: 4}\n").find("dem_substep"), std::string::npos);
  EXPECT_NE(error("coupling: {dem_substeps: 2.5}\n").find("whole number"), std::string::npos);
  EXPECT_NE(error("coupling: {dem_substeps: 0}\n").find("dem_substeps"), std::string::npos);
  EXPECT_NE(error("coupling: {grain_courant: 1.5}\n").find("grain_courant"), std::string::npos);
  EXPECT_NE(error("coupling: {grain_courant: 0.8, grain_courant_limit: 0.5}\n").find("grain_courant_limit"),
            std::string::npos);
  EXPECT_NE(error("coupling: {imposition: blnd}\n").find("blend"), std::string::npos);
  EXPECT_NE(error("coupling: {forcing_iterations: 0}\n").find("forcing_iterations"), std::string::npos);
  EXPECT_NE(error("coupling: {solid_fraction: {subdivisions: 5}}\n").find("even"), std::string::npos);
  EXPECT_NE(error("coupling: {min_density_ratio: -1}\n").find("min_density_ratio"), std::string::npos);
  EXPECT_NE(error("coupling: {cells_per_diameter: 0}\n").find("cells_per_diameter"), std::string::npos);

  SphereInBox scene;
  const dem::System sys = scene.system();
  cfd::FluidOptions fluid = scene.fluid();
  apply_cells_per_diameter(fluid, sys, 5);
  EXPECT_EQ(fluid.grid.cells, (std::array<int, 3>{30, 30, 30}));
}

// Inputs the coupling refuses before the first step, each naming what is wrong.
TEST(CoupledStep, RefusesInconsistentInput) {
  SphereInBox scene;
  auto message = [&](dem::System sys, cfd::FluidOptions fluid, CouplingOptions o) -> std::string {
    try {
      CoupledRun run(sys, wet_settings(fluid, o, 1e-3));
    } catch (const Error& e) {
      return std::string(dynamic_cast<const NumericalError*>(&e) ? "numerical: " : "config: ") + e.what();
    }
    return "(no error)";
  };
  const dem::System sys = scene.system();
  cfd::FluidOptions tilted = scene.fluid();
  tilted.gravity = {0, 0, -9.8};
  EXPECT_NE(message(sys, tilted, {}).find("config: coupling: the fluid's gravity"), std::string::npos);
  dem::System outside = sys;
  outside.grains[0].position.x() = -1e-4;
  EXPECT_NE(message(outside, scene.fluid(), {}).find("config: coupling: grain 0 has its centre at x"), std::string::npos);
  SphereInBox light = scene;
  light.density_ratio = 0.6;
  const std::string low = message(light.system(), scene.fluid(), {});
  EXPECT_NE(low.find("numerical: coupling: grain 0 has density ratio"), std::string::npos) << low;
  EXPECT_NE(low.find("0.6"), std::string::npos) << low;
  SphereInBox near_one = scene;
  near_one.density_ratio = 1.5;
  CouplingOptions no_inertia;
  no_inertia.internal_inertia = CouplingOptions::InternalInertia::kOff;
  EXPECT_NE(message(near_one.system(), scene.fluid(), no_inertia).find("below 1.95"), std::string::npos);
  EXPECT_EQ(message(near_one.system(), scene.fluid(), {}), "(no error)");
  dem::System fixed = light.system();
  fixed.grains[0].fixed = true;  // a support: never moves, so no added-mass lag
  EXPECT_EQ(message(fixed, scene.fluid(), {}), "(no error)");
  CouplingOptions bad;
  bad.grain_courant = 0;
  EXPECT_EQ(message(sys, scene.fluid(), bad),
            "config: coupling.grain_courant: value 0 is out of range; allowed: in (0, 1] cells");
  // The rule across keys, in the words read() gives it (without the file and line).
  CouplingOptions crossed;
  crossed.grain_courant = 0.8;
  crossed.grain_courant_limit = 0.5;
  EXPECT_EQ(message(sys, scene.fluid(), crossed),
            "config: coupling.grain_courant: 0.8 cells per step exceeds grain_courant_limit 0.5: every automatic "
            "step would stop the run");
  CouplingOptions odd;
  odd.solid_fraction.subdivisions = 5;
  EXPECT_NE(message(sys, scene.fluid(), odd).find("config: coupling.solid_fraction.subdivisions: must be even"),
            std::string::npos);
}

// The self-checks of a step: a grain out of the box names the face it crossed, a grain moving
// more than grain_courant_limit cells per step and a fluid that blew up stop with a
// NumericalError that names the fluid step and its time; a DEM step (simulate.time_step) beyond
// the DEM's critical step is refused unless simulate.force_time_step.
TEST(CoupledStep, SelfChecksStopWithTheStepAndTheCause) {
  SphereInBox scene;
  auto numerical = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const NumericalError& e) {
      return e.what();
    }
    return "(no error)";
  };
  {
    dem::System sys = scene.system();
    CoupledRun run(sys, fixed_fluid_step(sys, scene.fluid(), CouplingOptions{}, 1e-5, 1e-3));
    run.step();
    sys.grains[0].position.z() = -1e-5;
    const std::string m = numerical([&] { run.step(); });
    EXPECT_NE(m.find("coupling: step 1 (t = 1e-05 s"), std::string::npos) << m;
    EXPECT_NE(m.find("left the fluid box through face z-"), std::string::npos) << m;
  }
  {
    dem::System sys = scene.system();
    // A fixed fluid step of 1e-4 s (coupling.dem_substeps): the automatic one would keep within
    // the grain Courant number.
    CoupledRun run(sys, fixed_fluid_step(sys, scene.fluid(), CouplingOptions{}, 1e-4, 1e-3));
    sys.grains[0].velocity = Eigen::Vector3d(0, 0, 5.0);  // 5 m/s: 4 cells in 1e-4 s
    const std::string m = numerical([&] { run.step(); });
    EXPECT_NE(m.find("grain 0 would move 4"), std::string::npos) << m;
    EXPECT_NEAR(run.coupling().stable_time_step(), 0.5 * scene.h() / 5.0, 1e-12);
  }
  {
    dem::System sys = scene.system();
    CoupledRun run(sys, fixed_fluid_step(sys, scene.fluid(), CouplingOptions{}, 1e-5, 1e-3));
    run.coupling().fluid().velocity(0)(3, 4, 5) = std::numeric_limits<double>::quiet_NaN();
    const std::string m = numerical([&] { run.step(); });
    EXPECT_NE(m.find("coupling: step 0"), std::string::npos) << m;
    EXPECT_NE(m.find("not finite"), std::string::npos) << m;
  }
  {
    dem::System sys = scene.system();
    WetRunSettings s = wet_settings(scene.fluid(), CouplingOptions{}, 1e-3);
    const double critical = CoupledRun(sys, s).dem_critical_step();
    s.time.time_step = 100 * critical;
    std::string m = "(no error)";
    try {
      CoupledRun run(sys, s);
    } catch (const ConfigError& e) {
      m = e.what();
    }
    EXPECT_NE(m.find("simulate.time_step"), std::string::npos) << m;
    EXPECT_NE(m.find("beyond the stable limit"), std::string::npos) << m;
    s.dem.force_time_step = true;
    EXPECT_NO_THROW({ CoupledRun run(sys, s); });
  }
}

// The imposition rules on one sphere in fluid at rest moved at U: the staircase sets exactly the
// faces at least half solid and leaves the others; the reconstruction sets the faces inside to U
// and those outside to U (1 − φ/φ_nb), with weights in (0, 0.6) (header), and gives no exchange
// when the fluid already moves with the grain.
TEST(CoupledStep, ImpositionRulesSetTheFacesTheySay) {
  SphereInBox scene;
  dem::System sys = scene.system();
  const Eigen::Vector3d U(0.01, -0.02, 0.015);
  sys.grains[0].velocity = U;
  const cfd::Grid grid = scene.fluid().grid;
  SolidCoverage coverage(grid);
  coverage.update(sys);
  auto fields = [&](const Eigen::Vector3d& u0) {
    std::array<cfd::Field, 3> f{cfd::Field(grid.cells, u0.x()), cfd::Field(grid.cells, u0.y()), cfd::Field(grid.cells, u0.z())};
    return f;
  };
  {
    auto u = fields(Eigen::Vector3d::Zero());
    impose_rigid_velocity(coverage, sys, {&u[0], &u[1], &u[2]}, 1000, Imposition::kThreshold);
    int set = 0, left = 0;
    for (const FaceFraction& f : coverage.grain(0).faces) {
      const double v = u[f.axis](f.face[0], f.face[1], f.face[2]);
      if (f.fraction >= 0.5) {
        EXPECT_EQ(v, U[f.axis]);
        ++set;
      } else {
        EXPECT_EQ(v, 0.0);
        ++left;
      }
    }
    EXPECT_GT(set, 600);  // 3 components × π/6 × 8³ faces inside ≈ 800
    EXPECT_GT(left, 500);
    EXPECT_THROW(impose_rigid_velocity(coverage, sys, {&u[0], &u[1], &u[2]}, 1000, Imposition::kInterpolated), ConfigError);
  }
  InterpolatedImposition rule;
  rule.prepare(coverage, sys);
  EXPECT_GT(rule.rigid_faces(), 600u);
  EXPECT_GT(rule.reconstructed_faces(), 500u);
  {
    auto u = fields(Eigen::Vector3d::Zero());
    rule.impose(sys, {&u[0], &u[1], &u[2]}, 1000);
    const dem::Shape& shape = sys.shapes[0];
    const Eigen::Matrix3d to_body = sys.grains[0].rotation.transpose();
    int outside = 0;
    for (const FaceFraction& f : coverage.grain(0).faces) {
      const double v = u[f.axis](f.face[0], f.face[1], f.face[2]);
      const double phi = shape.phi.value(to_body * (face_position(grid, f.axis, f.face) - sys.grains[0].position));
      if (phi <= 0) {
        EXPECT_EQ(v, U[f.axis]);
      } else if (U[f.axis] != 0) {
        const double w = 1 - v / U[f.axis];  // u = U (1 − w)
        EXPECT_GT(w, 0.0);
        EXPECT_LT(w, 0.6);
        ++outside;
      }
    }
    EXPECT_GT(outside, 500);
  }
  {
    auto u = fields(U);
    const auto ex = rule.impose(sys, {&u[0], &u[1], &u[2]}, 1000);
    EXPECT_LT(ex[0].momentum.norm(), 1e-12 * 1000 * sys.shapes[0].volume * U.norm());
  }
}
