// The fluid solver of solver.hpp: construction (the options' derived constants, the slabs, the
// fields, the viscous scheme and the pressure solver). The method's pieces live by concern in
// boundaries.cpp, time_integration.cpp, projection.cpp, diagnostics.cpp and checkpoint.cpp, with
// the kernels in momentum.hpp and line_solver.hpp and the ranks' messages in slab_comm.hpp.
#include "idem/cfd/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "idem/cfd/poisson_mpi.hpp"
#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "slab_comm.hpp"

namespace idem::cfd {

FluidSolver::FluidSolver(const FluidOptions& options, FluidDistribution distribution)
    : options_(options), grid_(options.grid) {
  options_.check();
  n_ = grid_.cells;
  kb_ = 0;
  ke_ = n_[2];
  detail::SlabComm::Place place;
  if (distribution == FluidDistribution::kSlabs) {
    place = detail::SlabComm::world();
    rank_ = place.rank;
    ranks_ = place.ranks;
  }
  if (ranks_ > 1) {
    if (options_.pressure_solver != "fft")
      throw ConfigError(cat("scene.fluid.pressure_solver: ", options_.pressure_solver, " has no distributed form; over ",
                            ranks_, " MPI ranks the fluid uses fft (the z-slab FFT + tridiagonal solver)"));
    if (options_.periodic(2))
      throw ConfigError(cat("scene.fluid.boundaries: a periodic z cannot be split into slabs over ", ranks_,
                            " MPI ranks (the distributed Poisson solver solves along z directly); use one rank"));
    mpi_poisson_ = std::make_unique<MpiFftPoisson>(grid_, poisson_axes(options_.boundaries), options_.fft_planner);
    kb_ = mpi_poisson_->z0();
    ke_ = kb_ + mpi_poisson_->nz_local();
  }
  slabs_ = std::make_unique<detail::SlabComm>(place, kb_, ke_, n_[2], times_);
  if (ranks_ > 1) {
    const int planes = slabs_->min_over_ranks(ke_ - kb_);
    if (planes < 2)
      throw ConfigError(cat("scene.fluid.cells: ", n_[2], " cell planes along z are too few for ", ranks_,
                            " MPI ranks (each rank's z-slab needs at least 2 planes; the split gives one ", planes,
                            "): use fewer ranks or more cells"));
  }
  for (int a = 0; a < 3; ++a) {
    h_[a] = grid_.spacing(a);
    ih_[a] = 1.0 / h_[a];
    ih2_[a] = ih_[a] * ih_[a];
    periodic_[a] = options_.periodic(a);
    active_[a] = !(periodic_[a] && n_[a] == 1);
    // Gravity along a closed axis is balanced by the hydrostatic pressure; along a periodic one
    // it drives the flow.
    g_closed_[a] = periodic_[a] ? 0.0 : options_.gravity[a];
    accel_[a] = options_.body_force[a] + (periodic_[a] ? options_.gravity[a] : 0.0);
    x_ref_[a] = g_closed_[a] < 0 ? grid_.hi[a] : grid_.lo[a];
  }
  for (const auto& b : options_.boundaries)
    if (b.type == BoundaryType::kWall)
      for (int c = 0; c < 3; ++c) wall_speed_[c] = std::max(wall_speed_[c], std::fabs(b.velocity[c]));
  for (int c = 0; c < 3; ++c) {
    u_[c] = Field(n_, kb_, ke_);
    u_next_[c] = Field(n_, kb_, ke_);
    r_prev_[c] = Field(n_, kb_, ke_);
  }
  p_ = Field(n_, kb_, ke_);
  {
    // auto: implicit diffusion when the explicit viscous limit would set the step at the start
    // (the advective one from the wall speeds and the initial velocity).
    double rate = 0, visc = 0;
    for (int a = 0; a < 3; ++a)
      if (active_[a]) {
        rate += std::max(wall_speed_[a], std::fabs(options_.initial_velocity[a])) * ih_[a];
        visc += ih2_[a];
      }
    const double dt_adv = rate > 0 ? options_.cfl / rate : std::numeric_limits<double>::infinity();
    const double dt_visc = options_.diffusion_number / (options_.kinematic_viscosity * visc);
    implicit_ = options_.viscous_scheme == "implicit" || (options_.viscous_scheme == "auto" && dt_visc < dt_adv);
  }
  if (implicit_) build_viscous_lines();
  if (!mpi_poisson_)
    poisson_ = PoissonSolver::create(options_.pressure_solver, grid_, poisson_axes(options_.boundaries),
                                     options_.fft_planner, options_.cg_tolerance);
  const auto u0 = options_.initial_velocity;
  set_velocity([&](const std::array<double, 3>&) { return u0; });
}

FluidSolver::~FluidSolver() = default;

void FluidSolver::clip(std::array<int, 3>& lo, std::array<int, 3>& hi) const {
  if (ranks_ == 1) return;
  lo[2] = std::max(lo[2], kb_);
  if (!high_end()) hi[2] = std::min(hi[2], ke_);
}

}  // namespace idem::cfd
