// Settings of the fluid: the scene's `fluid` section (docs/file-formats.md, "YAML scenes"), read and checked through config::Section so that a misspelt key,
// a wrong type or an out-of-range value is a ConfigError naming the key, file and line.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "idem/cfd/grid.hpp"
#include "idem/io/config.hpp"
#include "idem/io/options.hpp"

namespace idem::cfd {

// The fluid (scene.fluid). Required keys when the section is present: box and cells. The
// physical keys are those of docs/file-formats.md, "YAML scenes"; the rest are documented extras with defaults.
struct FluidOptions {
  double density = 1000.0;               // kg/m³, ρ_f
  double kinematic_viscosity = 1.0e-6;   // m²/s, ν_f (μ = ρ ν)
  Grid grid;                             // box {min, max} (m) and cells [n_x, n_y, n_z]
  Boundaries boundaries;                 // per face; default: no-slip walls at rest
  std::array<double, 3> gravity{0, 0, 0};          // m/s², set from scene.gravity by the caller
  std::array<double, 3> body_force{0, 0, 0};       // m/s², extra uniform acceleration (e.g. a
                                                   // mean pressure gradient −(dp/dx)/ρ in a channel)
  std::array<double, 3> initial_velocity{0, 0, 0};  // m/s, uniform, projected at t = 0
  double cfl = 0.8;                // Courant number Δt·Σ_a max|u_a|/h_a (RK3 is stable to √3)
  double diffusion_number = 0.5;   // ν·Δt·Σ_a 1/h_a² (RK3 with the wall closure: stable to 0.544)
  double courant_limit = 1.8;      // stop with a NumericalError above this Courant number
  std::string viscous_scheme = "auto";  // explicit | implicit (Crank–Nicolson) | auto (solver.hpp)
  double implicit_diffusion_number = 4.0;  // cap of ν·Δt·Σ_a 1/h_a² with implicit diffusion
  std::string pressure_solver = "fft";  // fft | fft3 (exact, poisson.hpp) | cg (Jacobi-preconditioned CG)
  double cg_tolerance = 1.0e-12;        // relative residual for the cg solver
  std::string fft_planner = "estimate"; // estimate: reproducible plans; measure: timed plans
  double steady_tolerance = 0.0;   // m/s², stop when max|∂u/∂t| falls below (0: never)

  // Reads scene.fluid from `scene` (scene.gravity is the scene's, read with the grains' keys:
  // the caller copies it into `gravity`); returns false (reading nothing) when
  // the scene has no fluid section. Checks every value and the boundaries' consistency.
  // With `grid_optional` (the coupling around an assembly, which can size the fluid box to the
  // column's walls and the cells to the grains' diameter), `box` and `cells` may be left out:
  // has_box / has_cells say what was given, and the caller completes the grid, then check()s.
  bool read(config::Section& scene, bool grid_optional = false);
  bool has_box = true, has_cells = true;
  // The keys of scene.fluid, their ranges and names, and the consistency rule (options.hpp).
  static const config::OptionTable<FluidOptions>& options();
  // Every value in its range and the consistency of the whole set (also for options built in
  // code, as the tests do). Throws ConfigError "scene.fluid.KEY: reason": a value out of range,
  // a periodic face whose opposite is not periodic, a closed box with a net inflow, a velocity
  // on a face that is not a wall, too few cells, …
  void check() const;

  double dynamic_viscosity() const { return density * kinematic_viscosity; }  // Pa·s
  bool periodic(int axis) const { return boundaries[face_index(axis, 0)].type == BoundaryType::kPeriodic; }
};

// The name tables of FluidOptions' text choices: viscous_scheme, pressure_solver, fft_planner.
const config::Choices<std::string>& viscous_schemes();
const config::Choices<std::string>& pressure_solvers();
const config::Choices<std::string>& fft_planners();

// The boundary types' one name table ("wall", "slip", "periodic", "outlet").
const config::Choices<BoundaryType>& boundary_types();
// The boundary type named `name`; ConfigError listing the valid names and the closest one
// otherwise. `where` prefixes the message.
BoundaryType parse_boundary_type(const std::string& name, const std::string& where);

}  // namespace idem::cfd
