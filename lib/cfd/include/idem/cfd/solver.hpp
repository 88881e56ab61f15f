// The incompressible Navier–Stokes solver of the fluid alone (paper §2.3, eqs. 16–19, 21, 24–25):
//
//   ∂u/∂t + ∇·(u u) = −∇p'/ρ + ν Δu + a,   ∇·u = 0,   p = p' + ρ g_c·(x − x_ref)
//
// Space: second-order finite volumes on a uniform staggered (MAC) grid (grid.hpp). Advection in
// conservative (divergence) form with central interpolation, the energy-conserving choice on a
// MAC grid (Morinishi et al. 1998); diffusion with the standard 7-point Laplacian.
// Boundary closures by ghost values: a no-slip wall moving at U sets the tangential ghost to the
// quadratic extrapolation (8U − 6u₀ + u₁)/3, so the closure is second order at the wall and a
// parabolic profile (plane Poiseuille flow) is reproduced exactly; slip and outlet faces take a
// zero normal gradient; periodic faces wrap. The normal velocity on wall faces is the wall's
// normal velocity; on an outlet face it is extrapolated from the first interior face before the
// projection, which then corrects it with p' = 0 at the face.
//
// Time: the three-stage, third-order Runge–Kutta scheme of Wray (Spalart, Moser & Rogers 1991,
// γ = 8/15, 5/12, 3/4; ζ = 0, −17/60, −5/12; α = γ + ζ) with an exact projection after every
// stage (Chorin 1968; Le & Moin 1991): each stage predicts u*, lets the velocity constraint
// (the coupling's rigid-body velocities, eq. 23) overwrite what it prescribes, solves
// L φ = ∇·u*/(α Δt) (eq. 25) and sets u = u* − α Δt ∇φ (eq. 24), so ∇·u = 0 to round-off after
// every stage. Two treatments of diffusion (FluidOptions::viscous_scheme):
//   explicit  advection, diffusion and body force all in the RK3 stages: for fixed boundary data
//             the velocity is third-order accurate in time (the stages advance du/dt = P(R(u)),
//             P the discrete projection); Δt ≤ cfl/Σ_a(max|u_a|/h_a) and
//             Δt ≤ diffusion_number/(ν Σ_a 1/h_a²) (RK3 with the wall closure: stable to 0.544).
//   implicit  advection explicit (RK3), diffusion Crank–Nicolson over each stage, in delta form
//             and approximately factorised, (1 − β L_x)(1 − β L_y)(1 − β L_z) δ = RHS with
//             β = α Δt ν / 2 (Kim & Moin 1985's factorisation; tridiagonal and cyclic line
//             solves that keep the quadratic wall closure): second-order accurate in time, no
//             viscous stability limit; Δt ≤ cfl/Σ_a(max|u_a|/h_a), and for accuracy
//             Δt ≤ implicit_diffusion_number/(ν Σ_a 1/h_a²). The steady state is the same
//             discrete one (δ = 0 ⇔ R(u) − ∇p = 0).
//   auto      implicit when, at the start, the explicit viscous limit is below the advective one.
// The pressure, taken from the last stage's φ, is first-order accurate in time.
//
// Gravity: a uniform gravity g is the gradient of ρ g·x, so along every axis that is closed by
// walls or outlets it is balanced by the hydrostatic pressure exactly; it is split off (g_c,
// with x_ref the box's top corner against gravity, so an outlet holds the hydrostatic pressure
// of fluid at rest) and the solver advances the modified pressure p'. Along periodic axes no
// pressure can balance it, and it accelerates the fluid with the body force a.
//
// Axes one cell thick and periodic are inactive (a quasi-2D run in the other two): their
// derivatives vanish and are skipped.
//
// Threads: every loop is a TBB parallel loop whose iterations write disjoint cells; sums are
// formed per plane and added in plane order; FFTW plans are deterministic (FFTW_ESTIMATE).
// Results are bit-identical from run to run for a given thread count.
//
// MPI (FluidDistribution::kSlabs): the cells split into z-slabs, rank r holding the cell
// planes [plane_begin(), plane_end()) that the distributed Poisson solver gives it
// (poisson_mpi.hpp), with one ghost plane on each side (Field's z window). A rank owns the faces
// of its planes along x and y, and the z faces [plane_begin(), plane_end()) (the last rank also
// face n_z); it updates only what it owns, and every field's ghost planes are exchanged with the
// neighbours after each update that a stencil reads across the cut (the halo: whole padded
// planes), on a duplicate of MPI_COMM_WORLD that the solver owns, so that no other module's
// messages can match the solver's. The z boundary conditions are the end ranks'. Every
// operation is the serial one on the same operands:
//   - the Crank–Nicolson line solves along z run the serial Thomas recurrences across the ranks,
//     pipelined over the y rows (the forward sweep passes each row's last value up, the backward
//     sweep its first value down);
//   - the projection's Poisson solve is MpiFftPoisson, bit for bit the serial "fft" solver;
//   - maxima are reduced (exact in any order); sums are formed per plane and the plane sums
//     gathered and added in plane order;
// so the velocity and pressure are the serial ones bit for bit at any rank count
// (cli.simulate_mpi_wet).
// Every rank must make the same calls in the same order (the time step, the diagnostics, the
// output and the checkpoints are collective); pressure(), pressure_gradient() and the other
// per-cell queries, and writes through velocity(), are for the rank's own planes (one plane
// beyond them may be read). A periodic z is not supported (the Poisson solver's limit), and
// each rank needs at least two planes.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <vector>

#include "idem/cfd/grid.hpp"
#include "idem/cfd/options.hpp"
#include "idem/cfd/poisson.hpp"
#include "idem/io/h5.hpp"

namespace idem::cfd {

// What one step did.
struct StepInfo {
  double dt = 0;                // s
  double courant = 0;           // Δt·Σ_a max|u_a|/h_a at the start of the step
  double diffusion_number = 0;  // ν·Δt·Σ_a 1/h_a²
  double max_velocity = 0;      // m/s, largest |u_a| on any face after the step
  double change_rate = -1;      // m/s², max|u(t+Δt) − u(t)|/Δt when tracked, else −1
};

// How the solver spreads over processes (the header's MPI paragraph).
enum class FluidDistribution {
  kSerial,  // the whole grid in this process
  kSlabs,   // z-slabs over MPI_COMM_WORLD (MPI initialised); one rank is kSerial
};

class MpiFftPoisson;
namespace detail {
class SlabComm;
}

// Where a solver's time went (s, this rank, since construction): for the distributed cost model
// (bench/mpi_wet_scaling.sh). The rest of step() is the kernels' compute.
struct FluidTimes {
  double poisson = 0;  // the pressure solves (distributed: the transposes included)
  double halo = 0;     // ghost-plane exchanges (0 on one rank)
  double z_lines = 0;  // the Crank–Nicolson solves along z (one rank: with the sum u* = u + δ that ends
                       // them; distributed: the pipeline waits included)
  double reduce = 0;   // reductions and gathers of sums (0 on one rank)
  double step = 0;     // step() as a whole
};

class FluidSolver {
 public:
  // Checks `options` (ConfigError), plans the pressure solver, and sets and projects the
  // initial velocity. kSlabs: collective; ConfigError for a periodic z, a pressure solver other
  // than "fft", or fewer than two cell planes on some rank.
  explicit FluidSolver(const FluidOptions& options, FluidDistribution distribution = FluidDistribution::kSerial);
  ~FluidSolver();
  FluidSolver(const FluidSolver&) = delete;
  FluidSolver& operator=(const FluidSolver&) = delete;

  const FluidOptions& options() const { return options_; }
  // Whether diffusion is implicit (Crank–Nicolson) in this run (options().viscous_scheme).
  bool implicit_viscosity() const { return implicit_; }
  const Grid& grid() const { return grid_; }
  double time() const { return time_; }          // s
  long step_count() const { return steps_; }
  // Decomposed over more than one rank; this rank's cell planes [plane_begin, plane_end).
  bool distributed() const { return ranks_ > 1; }
  int plane_begin() const { return kb_; }
  int plane_end() const { return ke_; }
  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  const FluidTimes& times() const { return times_; }

  // A checkpoint's share of the solver: the velocity components and the pressure with their
  // ghost layers, the time and the step count, into / from group `g` (a restored solver continues
  // to the same bits; the grid and options must be the ones it was saved with: SchemaError).
  // Distributed: collective; rank 0 gathers the whole fields and writes them into *g (the serial
  // solver's datasets), the other ranks pass nullptr; restore_state reads them on every rank.
  void save_state(const h5::Group& g) const { save_state(&g); }
  void save_state(const h5::Group* g) const;
  void restore_state(const h5::Group& g);

  // The largest time step (s) the options' cfl and diffusion_number allow now.
  double stable_time_step() const;
  // Courant and diffusion numbers a step of `dt` (s) would have now.
  double courant_number(double dt) const;
  double diffusion_number(double dt) const;
  // Advances the fluid by `dt` (s). Throws NumericalError, naming the step, the time, the
  // Courant and diffusion numbers and the likely cause, when the velocity is not finite or the
  // Courant number exceeds options().courant_limit.
  StepInfo step(double dt);
  // Whether step() measures max|∂u/∂t| (an extra copy of the velocity per step).
  void set_track_change(bool on) { track_change_ = on; }

  // ---- state
  // The face velocity component `axis` (m/s), in the padded layout of grid.hpp. After a change
  // made from outside, call project().
  const Field& velocity(int axis) const { return u_[axis]; }
  Field& velocity(int axis) {
    umax_valid_ = false;
    return u_[axis];
  }
  // Kinematic modified pressure p'/ρ (m²/s²) at cell centres, from the last projection.
  const Field& kinematic_pressure() const { return p_; }
  // Pressure (Pa) at the centre of cell (i, j, k), the hydrostatic part included.
  double pressure(int i, int j, int k) const;
  // Sets the velocity from a function of position (m → m/s, sampled at face centres), applies
  // the boundary conditions and projects. For analytic initial fields.
  void set_velocity(const std::function<std::array<double, 3>(const std::array<double, 3>&)>& velocity);
  // Applies the boundary conditions and makes the current velocity divergence-free.
  void project();

  // ---- coupling (lib/coupling): prescribed velocities and the hydrodynamic force density
  // Called after each stage's prediction and before its projection, with the stage's time (s):
  // it may overwrite any face velocity (e.g. the rigid-body velocity v + ω × r of the cells a
  // grain covers, eq. 23); the projection then removes the divergence this creates (eq. 24–25).
  using VelocityConstraint = std::function<void(FluidSolver& solver, double time)>;
  void set_velocity_constraint(VelocityConstraint constraint) {
    constraint_ = std::move(constraint);
    update_zero_components();
  }
  // ∇p (Pa/m) at the centre of cell (i, j, k), the hydrostatic part included.
  std::array<double, 3> pressure_gradient(int i, int j, int k) const;
  // μΔu (N/m³) at the centre of cell (i, j, k).
  std::array<double, 3> viscous_force_density(int i, int j, int k) const;
  // −∇p + μΔu (N/m³): times a covered cell's volume, its term of the force of eq. 33.
  std::array<double, 3> force_density(int i, int j, int k) const;

  // ---- diagnostics and output
  double max_divergence() const;     // 1/s, max over cells of |∇·u|
  double kinetic_energy() const;     // J, ½ ρ Σ |u|² V over cells (cell-centred velocity)
  double max_velocity() const;       // m/s, largest |u_a| on any face
  // Velocity interpolated to cell centres, [z][y][x][3] (m/s); pressure [z][y][x] (Pa).
  // Distributed: collective; rank 0 receives the whole grid, the other ranks an empty vector.
  void cell_velocities(std::vector<double>& out) const;
  void cell_pressures(std::vector<double>& out) const;

 private:
  // Defined by concern in lib/cfd/src: solver.cpp (construction), boundaries.cpp (face values,
  // ghosts, the viscous lines' closures), time_integration.cpp (the RK3 stages, Crank–Nicolson,
  // the step size), projection.cpp, diagnostics.cpp, checkpoint.cpp; the slabs' messages in
  // slab_comm.hpp.
  void apply_face_bcs();
  void fill_ghosts();
  void halo_velocity();
  void fill_pressure_ghosts();
  void build_viscous_lines();
  void predict(int stage, double dt);
  void solve_viscous(int c, double beta);
  void project_with(double tau);
  double* poisson_rhs();
  void poisson_solve();
  std::array<double, 3> max_abs_velocity() const;
  void update_zero_components();
  [[noreturn]] void fail_unstable(const std::string& what, double dt, double umax) const;
  // ---- the slabs (no-ops on one rank)
  // Restricts a box's z range to this rank's share: planes from plane_begin(), up to
  // plane_end() except on the last rank, which keeps what lies beyond (face n_z, ghosts).
  void clip(std::array<int, 3>& lo, std::array<int, 3>& hi) const;
  bool low_end() const { return kb_ == 0; }
  bool high_end() const { return ke_ == n_[2]; }

  FluidOptions options_;
  Grid grid_;
  std::array<int, 3> n_{};
  std::array<double, 3> h_{}, ih_{}, ih2_{};
  std::array<bool, 3> periodic_{}, active_{};
  std::array<double, 3> accel_{}, g_closed_{}, x_ref_{};
  double wall_speed_[3] = {0, 0, 0};  // largest wall velocity per component, for the Courant number
  std::array<Field, 3> u_, u_next_, r_prev_, u_old_;
  Field p_;
  std::unique_ptr<PoissonSolver> poisson_;
  std::unique_ptr<MpiFftPoisson> mpi_poisson_;
  int kb_ = 0, ke_ = 0, rank_ = 0, ranks_ = 1;
  mutable FluidTimes times_;
  std::unique_ptr<detail::SlabComm> slabs_;  // the exchanges with the other ranks' slabs
  VelocityConstraint constraint_;
  double time_ = 0;
  long steps_ = 0;
  bool track_change_ = false;
  bool implicit_ = false;
  // Per component c and axis a: the rows (lower, diagonal, upper; 1/m²) of the 1D second
  // difference along a on the line of c's unknowns, with its end closures.
  std::array<std::array<std::vector<std::array<double, 3>>, 3>, 3> line_rows_;
  // Per component: identically zero and bound to stay so (the component along an inactive axis,
  // with no forcing, wall motion or constraint along it, in a quasi-2D run): not advanced.
  std::array<bool, 3> zero_component_{};
  mutable std::array<double, 3> umax_{};
  mutable bool umax_valid_ = false;
};

}  // namespace idem::cfd
