// One sphere in a closed box of fluid, for the coupled-step tests: the sphere's exact signed
// distance sampled on a level-set grid (coupling_shapes.hpp), no walls for the DEM (the fluid's
// walls are far), no global damping (it would hide exactly what the tests measure). And the
// settings of the coupled loop that steps it (coupling::CoupledRun, coupled_run.hpp).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "coupling_shapes.hpp"
#include "idem/cfd/options.hpp"
#include "idem/core/parallel.hpp"
#include "idem/coupling/coupled_run.hpp"
#include "idem/dem/system.hpp"
#include "idem/dem/timestep.hpp"

namespace idem::test {

// Every binary that includes this header runs its tests on one thread (the timings they print are
// per thread, and the figures must not depend on the machine); one registration per binary.
struct OneThread : ::testing::Environment {
  void SetUp() override { set_thread_count(1); }
};
inline const ::testing::Environment* const kOneThread = ::testing::AddGlobalTestEnvironment(new OneThread);

struct SphereInBox {
  double diameter = 1e-3;               // m
  double density_ratio = 2.5;           // ρ_s/ρ_f
  double fluid_density = 1000;          // kg/m³
  double viscosity = 1e-6;              // m²/s, kinematic
  double cells_per_diameter = 8;
  Eigen::Vector3d box_diameters{6, 6, 6};  // box edges in diameters
  Eigen::Vector3d centre_fraction{0.5, 0.5, 0.5};  // sphere centre as a fraction of the box
  Eigen::Vector3d offset_cells{0.31, -0.17, 0.23};  // off the grid's symmetry, in cells
  double level_set_cells_per_radius = 10;
  Eigen::Vector3d gravity{0, 0, -9.81};

  double radius() const { return 0.5 * diameter; }
  double h() const { return diameter / cells_per_diameter; }

  cfd::FluidOptions fluid() const {
    cfd::FluidOptions o;
    o.density = fluid_density;
    o.kinematic_viscosity = viscosity;
    for (int a = 0; a < 3; ++a) {
      o.grid.lo[a] = 0;
      o.grid.hi[a] = box_diameters[a] * diameter;
      o.grid.cells[a] = static_cast<int>(std::lround(box_diameters[a] * cells_per_diameter));
    }
    o.gravity = {gravity.x(), gravity.y(), gravity.z()};
    return o;  // no-slip walls at rest on every face (the default)
  }

  dem::System system() const {
    dem::System sys = one_grain(sphere(radius(), 200, level_set_cells_per_radius),
                                (centre_fraction.cwiseProduct(box_diameters) * diameter + offset_cells * h()).eval(),
                                Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())));
    sys.gravity = gravity;
    sys.material.density = density_ratio * fluid_density;
    sys.material.global_damping = 0;
    sys.assign_mass_properties();
    return sys;
  }
};

// The settings of a coupled run from t = 0 to end_time (s): the DEM's automatic step (simulate.
// safety of its critical step) and, unless the caller sets coupling.dem_substeps, the automatic
// fluid step (the whole DEM steps within the coupled stable step); a frame every twentieth of
// the run (the tests read the state itself).
inline coupling::WetRunSettings wet_settings(const cfd::FluidOptions& fluid, const coupling::CouplingOptions& options,
                                             double end_time) {
  coupling::WetRunSettings s;
  s.time.end_time = end_time;
  s.time.output_interval = end_time / 20;
  s.fluid = fluid;
  s.coupling = options;
  return s;
}

// The same with every fluid step exactly `fluid_step` (s): coupling.dem_substeps = n DEM steps of
// simulate.time_step = fluid_step / n, n the fewest that keep the DEM step within its automatic
// one for `system` (dem/timestep.hpp). A run to end_time = N × fluid_step takes N such steps.
inline coupling::WetRunSettings fixed_fluid_step(const dem::System& system, const cfd::FluidOptions& fluid,
                                                 const coupling::CouplingOptions& options, double fluid_step,
                                                 double end_time) {
  coupling::WetRunSettings s = wet_settings(fluid, options, end_time);
  const double automatic = dem::stable_time_step(system, s.dem.expected_contact_nodes, s.dem.safety).chosen;
  const int n = std::max(1, static_cast<int>(std::ceil(fluid_step / automatic * (1 - 1e-12))));
  s.coupling.dem_substeps = n;
  s.time.time_step = fluid_step / n;
  return s;
}

}  // namespace idem::test
