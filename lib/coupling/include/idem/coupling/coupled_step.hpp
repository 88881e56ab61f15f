// The fluid half of a time step of the resolved CFD-iDEM coupling (paper §2.3, eqs. 20–33): the
// fluid advances by Δt around grains held at their state at t, and gives each grain the
// hydrodynamic load that the DEM then holds through its own steps of that Δt. FluidCoupling does
// steps 1–3 below; the loop that alternates them with the DEM (step 4) is CoupledRun's
// (coupled_run.hpp), the one loop every wet run, validation and benchmark goes through.
//
//   1. coverage      the solid fraction of every grain at x(t), q(t) (solid_fraction.hpp)
//   2. fluid         one RK3 step of cfd::FluidSolver; in each of its three stages the velocity
//                    constraint imposes u_p = v + ω × (x − x_c) (eq. 23 with its sign corrected,
//                    rigid_velocity.hpp) on the covered faces, between the prediction (eq. 21)
//                    and the projection (eqs. 24–25); the momentum each imposition gives the
//                    fluid is recorded per grain (eq. 22)
//   3. load          force and torque on each grain (below)
//   4. DEM           (CoupledRun) n steps of the DEM's own step, Δt = n × its step, with
//                    Grain::external_force and external_torque set to that load (eq. 20's F_f,p)
//
// The load. Integrate the fluid's momentum equation over the grain's volume Ω_p, as the
// immersed-boundary method sees it (fluid fills Ω_p too and the forcing f of eq. 22 holds it to
// the rigid motion): ρ_f Du/Dt = −∇p + μΔu + ρ_f g + f. Ω_p moves with the fluid at its surface
// (no slip), so it is a material volume and
//
//   F = ∮ σ·n dA = ∫_p (−∇p + μΔu) dV = −∫_p f dV  +  ρ_f d/dt ∫_p u dV  −  ρ_f V g         (*)
//
// (Kempe & Fröhlich 2012, J. Comput. Phys. 231, 3663, their eq. 17; Uhlmann 2005 takes the middle
// term as ρ_f V dv/dt, which makes the scheme unstable below ρ_s/ρ_f ≈ 1.2). The solver holds
// gravity apart (cfd/solver.hpp): along axes closed by walls or outlets it advances p' with
// p = p' + ρ_f g·(x − x_ref), so the fluid it integrates feels no gravity there, and along periodic
// axes it adds g to the fluid as a body force a. Either way, with FluidOptions::body_force read as
// a mean pressure gradient (−∇P_mean = ρ_f a_body, which acts on the grain as ρ_f V a_body and on
// the fluid inside it alike), (*) becomes, term by term, what this class computes:
//
//   exchange   −Σ_stages ΔP_s / Δt      the reaction to the momentum ΔP_s that the imposition of
//                                        stage s gave the fluid (rigid_velocity.hpp): −∫ f dV
//   inertia    ρ_f (I(t+Δt) − I(t)) / Δt, I = Σ_faces w_g,f u_f V_cell e_a(f): the fluid's
//                                        momentum inside the grain (w: the grain's share of the
//                                        face's control volume), on the coverage at x(t) for both
//                                        ends of the step, so it is ∫_p ∂u/∂t dV; the flux term
//                                        ∮ u (u_p·n) dA that a moving Ω_p adds vanishes for a rigid
//                                        velocity field (∫ ∇·(u_p u_p) dV = ∫ ω×(ω×r) dV = 0 about
//                                        the centre of mass)
//              (that is internal_inertia: fluid; the default, rigid, takes the fluid the imposition
//              holds as moving with the grain: ρ_f Σ_faces w_g,f V_cell (Δv + Δω × r_f)·e_a(f)
//              e_a(f) / Δt from the grain's own velocity change over the last step, because the
//              face sum fails at Re of the hundreds: CouplingOptions::internal_inertia)
//   buoyancy   −ρ_f V g                  with V = Shape::volume, the volume the grain's mass
//                                        m = ρ_s V comes from (dem::System::assign_mass_properties)
//
// and the torques likewise: −Σ ΔL_s/Δt, ρ_f d/dt Σ w (x_f − x_c) × e_a u_f V, and no buoyancy
// torque (a homogeneous grain's centre of buoyancy is its centre of mass, the body origin).
// Why the buoyancy is exactly ρ_f g V. The hydrostatic pressure ρ_f g·(x − x_ref) is linear, so
// its force on any closed surface is −ρ_f g × (the enclosed volume) by the divergence theorem:
// nothing in it needs the grid. Taking it analytically with the grain's own V, a grain at rest
// in fluid at rest feels (m − ρ_f V) g = (ρ_s − ρ_f) V g, zero to the last bit when ρ_s = ρ_f;
// and the fluid, which never sees the hydrostatic part, stays at rest to the last bit, so the
// exchange and inertia terms are zero too. Eq. 33 with the hydrostatic pressure inside
// (hydrodynamic_force.hpp's stress_loads) would instead give ρ_f g V_coverage, and V_coverage
// differs from V by the sub-cube quadrature (~0.3 % at 8 cells per diameter) and the level set's
// own volume error (~0.5 % at 20 voxels per diameter): a neutrally buoyant grain would sink or
// rise at ~0.005 g.
//
// Stability. The load of step n reacts to the change of grain velocity between steps n − 1 and
// n, so the added mass acts one step late: for a sphere, m (v_{n+1} − v_n) = −C_m ρ_f V (v_n −
// v_{n−1}) + …, whose parasitic root is −C_m ρ_f/ρ_s (C_m = 1/2): stable while ρ_s/ρ_f > C_m, and
// with inertia disabled (Uhlmann's force without his rigid-body term) while ρ_s/ρ_f > 1 + C_m.
// Irregular grains have larger added-mass coefficients across their flat sides; the constructor
// refuses grains lighter than min_density_ratio (1 more without the inertia term), and every step
// checks that no grain's surface moves more than grain_courant_limit cells in one fluid step and
// that no hydrodynamic force exceeds max_load_ratio times the grain's weight: a growing
// oscillation trips one of them (the automatic step shrinks with the grain's speed, so the second
// is the one that fires when the step is automatic). The bound holds for Imposition::kThreshold,
// whose discrete C_m is 0.66, 0.57, 0.54 at 4, 8, 16 cells per diameter with the default
// threshold 0.15 and the shell's added mass subtracted (0.93, 0.70, 0.60 without; 0.62, 0.56,
// 0.54 with ½). With ½, measured on a sphere at 8 cells per diameter
// over 60 steps with the face-sum inertia, it is
// stable at ρ_s/ρ_f = 0.5 and diverges at 0.45 (without the inertia term it is still bounded at
// 1.4); with the rigid form, over 200 steps (bench_coupling stress), stable at 0.6 and stopped by
// the load check at 0.5 (step 96). With the default threshold 0.15 and the rigid form: stable at
// 0.8, stopped at 0.6 (step 13); with the shell's added mass subtracted too (the default), over
// 400 steps: 0.9 and above as at 2.5, 0.8 and 0.7 bounded but with transients of 6× and 30× the
// grain's speed at 0.9, 0.6 stopped. The guard min_density_ratio is 0.95. kBlend and
// kInterpolated hold fluid outside the surface and act with C_m ≈ 1.3 (blend, growing with the
// steps) and 1.3–2.2 (interpolated, 8 and 4 cells per diameter), which moves the bound up with
// them: the interpolated sphere at ρ_s/ρ_f = 1.5 blows up at 4 cells per diameter.
//
// Accuracy (one sphere; the table in rigid_velocity.hpp): the staircase of faces at least half
// solid gives the initial acceleration within 2–3 %, but its no-slip sits about a quarter cell
// inside the surface, so the torque of a spinning sphere is 20 % low at 8 cells per diameter and
// the Stokes drag 10 % low, both converging at first order in h/d (torque 0.65, 0.80, 0.90 at 4,
// 8, 16 cells per diameter). The default threshold 0.15 (CouplingOptions::threshold) puts it at
// the surface: drag and torque within 3 % at 4 and 8 cells per diameter; the added mass of the
// shell it holds beyond the surface is given back (CouplingOptions::subtract_shell_added_mass),
// leaving C_m = 0.57 at 8 (the initial acceleration 2 % low at ρ_s/ρ_f = 2.5). With Crank–Nicolson diffusion at diffusion
// numbers of order 2 the implicit solve also relaxes the imposed velocity within each stage (the
// constraint acts after it): the spinning sphere's torque falls from 0.80 to 0.68 of Stokes'.
// Validations therefore run the fluid's diffusion explicitly.
//
// Work follows the grains: the coupling touches only the cells and faces their coverage lists.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "idem/cfd/options.hpp"
#include "idem/cfd/solver.hpp"
#include "idem/coupling/hydrodynamic_force.hpp"
#include "idem/coupling/interpolated_velocity.hpp"
#include "idem/coupling/solid_fraction.hpp"
#include "idem/dem/system.hpp"
#include "idem/io/config.hpp"
#include "idem/io/options.hpp"

namespace idem::coupling {

// The `coupling` section of a wet run. The fluid's own settings (density, viscosity, box, cells,
// boundaries) stay in scene.fluid (cfd::FluidOptions).
struct CouplingOptions {
  // Fluid cells per grain diameter (the mean equivalent diameter of the grains' shapes); when
  // set it replaces scene.fluid.cells: n_a = max(2, round(L_a · cells_per_diameter / d)).
  std::optional<double> cells_per_diameter;
  // DEM steps per fluid step: the fluid step is this many DEM steps (simulate.time_step, or the
  // DEM's automatic step). nullopt ("auto"): as many as fit in the coupled stable step
  // (FluidCoupling::stable_time_step) at the start of each fluid step, at least one.
  std::optional<int> dem_substeps;
  Imposition imposition = Imposition::kThreshold;  // partly covered faces (rigid_velocity.hpp)
  // kThreshold: a face moves with the grain when its control volume is at least this solid
  // (rigid_velocity.hpp). ½ (the face centre inside) leaves the staircase's no-slip about a
  // quarter cell inside the surface: drag and torque 10 % and 20 % low at 8 cells per diameter.
  // 0.15 is calibrated, as Breugem (2012, J. Comput. Phys. 231, 4469) calibrated his retraction
  // of the forcing points, on one case, the Stokes drag of a periodic array of spheres (Hasimoto
  // 1959) at 8 cells per diameter: 0.906 (½), 0.948 (0.3), 0.967 (0.25), 1.001 (0.15) of it.
  // Checked where it was not fitted (test_coupled_step_slow.cpp): the same drag at 4 cells per
  // diameter 0.988; a spinning sphere's torque 1.015, 1.026 of Stokes' at 4, 8; the settling
  // velocity at Re 0.1 in a closed duct +3.8 % (4). What it costs: the fluid held rigid reaches
  // past the surface, so the added mass is larger, C_m = 0.93, 0.70, 0.60 at 4, 8, 16 cells per
  // diameter against ½ (0.62, 0.56, 0.54 with ½), unless subtract_shell_added_mass (below, the
  // default) gives the shell's share back: 0.66, 0.57, 0.54.
  double threshold = 0.15;
  // With internal_inertia: rigid. The faces a threshold below ½ holds reach past the surface, a
  // shell of volume V_held − V moving with the grain; in an impulsive (potential-flow) start a
  // body of volume V_held entrains ½ ρ_f V_held, not the grain's ½ ρ_f V, and the shell's excess
  // is the discretisation's. Added back (the same lagged Δv/Δt as the rigid form): ½ ρ_f (P_held −
  // V Δv)/Δt, P_held the held faces' momentum per unit ρ_f for the translation Δv (its rotation is
  // left: a potential flow has no rotational added mass, and the shell's rotational inertia is
  // the no-slip the torque needs). Measured C_m at 4, 8, 16 cells per diameter: 0.66, 0.57, 0.54
  // (without: 0.93, 0.70, 0.60); steady drag and torque unchanged (Δv = 0).
  bool subtract_shell_added_mass = true;
  // Imposition and projection passes per RK stage (≥ 2: multi-direct forcing, Luo et al. 2007).
  // Measured at 8 cells per diameter with 3 passes: the blend's settling error falls (4 cells per
  // diameter: +19 % → +6 %) but its added mass and torque grow (C_m 1.43, torque 1.12); the
  // staircase is unchanged (its error is spatial). Each pass costs a pressure solve.
  int forcing_iterations = 1;
  // The ρ_f d/dt ∫_p u dV term (above, "inertia"): how it is evaluated.
  //   rigid  ρ_f V Δv/Δt and (ρ_f/ρ_s) ΔL/Δt, the fluid inside the grain moving with it (Uhlmann
  //          2005's rigid-body form), from the grain's velocity and lab angular momentum change
  //          over the previous fluid step (the latest known); the default.
  //   fluid  Kempe & Fröhlich's sum of the fluid momentum on the grain's faces at both ends of
  //          the step, on the coverage at x(t). Measured wrong at Re of the hundreds: faces newly
  //          covered in front still carry the slower fluid's velocity at the step's start, and
  //          their jump to u_p cancels the exchange term's reaction for them, a forward thrust that
  //          grows with speed (the DKT leader at Re ≈ 250: +91 % speed, a single d = 1.67 mm sphere
  //          still accelerating at 2.3× its terminal velocity; test_dkt_slow.cpp); at Re ≈ 1 it
  //          differs from rigid by 0.5 %.
  //   off    no such term (stable only above ρ_s/ρ_f ≈ 1 + C_m).
  // Both forms give the added-mass recursion m Δv_{n+1} = −C_m ρ_f V Δv_n (the exchange's
  // −(1 + C_m) ρ_f V Δv_n plus the inertia's ρ_f V Δv_n): stable while ρ_s/ρ_f > C_m.
  enum class InternalInertia { kRigid, kFluid, kOff };
  InternalInertia internal_inertia = InternalInertia::kRigid;
  double grain_courant = 0.5;        // automatic Δt: a grain's surface moves at most this many cells
  double response_fraction = 0.1;    // automatic Δt: at most this fraction of the viscous response
                                     // time τ_p = (ρ_s/ρ_f + ½) d²/(18 ν) (the drag is explicit)
  double grain_courant_limit = 1.0;  // NumericalError when a grain's surface moves more in one step
  double min_density_ratio = 0.95;   // ρ_s/ρ_f below this (plus 1 without the inertia term): refused
  double max_load_ratio = 1e4;       // NumericalError when |F_hydro| exceeds this × the grain's weight m|g|
  SolidFractionOptions solid_fraction;
  // Wet runs (coupled_run.hpp): seconds between fluid snapshots in the run file (nullopt, "auto":
  // kAutoFluidFrames over the run, but no closer than the grains' simulate.output_interval: a
  // fluid frame holds five numbers per cell, a grain frame thirteen per grain); and, for an
  // assembly whose scene.fluid has
  // no box, the tank around the column: from the back wall to tank_length mean diameters along
  // x (closed there by a DEM wall as well), between the side walls along y, and from the floor
  // to tank_headroom diameters above the top of the column along z.
  std::optional<double> fluid_output_interval;
  static constexpr double kAutoFluidFrames = 50;
  double tank_length = 60;    // mean grain diameters
  double tank_headroom = 4;   // mean grain diameters

  // The keys of the `coupling` section, their ranges and the rules between them (options.hpp).
  static const config::OptionTable<CouplingOptions>& options();
  // Reads root.coupling (every key optional). ConfigError naming the key, file and line.
  void read(config::Section& root);
  // ConfigError "coupling.KEY: ..." unless every value is usable, in the words a bad YAML value gets.
  void check() const;
};

// The one name table of CouplingOptions::InternalInertia ("rigid", "fluid", "off").
const config::Choices<CouplingOptions::InternalInertia>& internal_inertias();

// The mean over the grains of their shapes' equivalent diameters (m; 0 without grains);
// ConfigError for a grain whose shape index is out of range.
double mean_equivalent_diameter(const dem::System& system);

// Sets fluid.grid.cells from options.cells_per_diameter and the mean equivalent diameter of the
// shapes the grains use; ConfigError when that diameter is not positive.
void apply_cells_per_diameter(cfd::FluidOptions& fluid, const dem::System& system, double cells_per_diameter);

// The hydrodynamic load on one grain, split as in (*) above; lab frame, torques about the
// grain's centre of mass.
struct GrainLoad {
  HydrodynamicLoad exchange;  // −Σ_s ΔP_s/Δt, −Σ_s ΔL_s/Δt (N, N m)
  HydrodynamicLoad inertia;   // ρ_f d/dt ∫_p u dV and its moment (N, N m); zero when disabled
  HydrodynamicLoad buoyancy;  // −ρ_f V g (N); no torque
  HydrodynamicLoad total() const {
    HydrodynamicLoad t;
    t.force = exchange.force + inertia.force + buoyancy.force;
    t.torque = exchange.torque + inertia.torque + buoyancy.torque;
    return t;
  }
};

// What the fluid half of a coupled step did.
struct FluidStepInfo {
  double dt = 0;                    // s, the fluid step
  cfd::StepInfo fluid;              // the solver's report
  double max_grain_courant = 0;     // largest (|v| + |ω| r_bound) Δt / h_min over the grains
  std::size_t covered_cells = 0;    // Σ over grains of the cells with solid
  double seconds_coverage = 0, seconds_fluid = 0;  // wall time of the phases
};

class FluidCoupling {
 public:
  // Couples `system` (its shapes, grains, walls, material and gravity) to a fluid with
  // `fluid`'s settings. fluid.gravity must be system.gravity.
  // ConfigError: bad options, gravity that differs, a grain whose centre lies outside the fluid
  // box, a grain without mass. NumericalError: a grain whose density ratio ρ_s/ρ_f is below the
  // stable bound (see Stability above), naming the grain, its ratio and the bound.
  // distribution: the fluid's (cfd/solver.hpp); kSlabs splits it into z-slabs over the MPI ranks,
  // every rank calling every method in the same order with the same grains (all of them, their
  // states current: a decomposed DEM gathers them before each fluid step, coupled_run.cpp). The
  // coverage and the loads are then computed on every rank alike, the serial ones bit for bit
  // (rigid_velocity.cpp gathers the covered faces' velocities); ConfigError for the interpolated
  // imposition and the fluid internal-inertia form, which read the fluid per grain.
  FluidCoupling(dem::System& system, const cfd::FluidOptions& fluid, const CouplingOptions& options,
                cfd::FluidDistribution distribution = cfd::FluidDistribution::kSerial);
  ~FluidCoupling();
  FluidCoupling(const FluidCoupling&) = delete;
  FluidCoupling& operator=(const FluidCoupling&) = delete;

  // The largest fluid step (s) now: the solver's (cfl, diffusion_number) and the grains'
  // (grain_courant cells per step at the fastest grain surface; from rest under the grain's
  // buoyant weight (1 − ρ_f/ρ_s) g: ½ a Δt² ≤ grain_courant · h_min; and response_fraction of
  // the grain's Stokes response time, since the drag of step n acts in step n + 1: explicit
  // relaxation, unstable beyond about 2 τ_p and inaccurate well before).
  double stable_time_step() const;

  // Steps 1–3 above: the fluid from t to t + dt around the grains as they are, and the load,
  // which is also written into each grain's external_force and external_torque. NumericalError,
  // prefixed with the fluid step and its time: a non-finite fluid or load, a grain outside the
  // fluid box (naming the face it crossed), a grain moving more than grain_courant_limit cells
  // in dt, the fluid solver's own checks.
  FluidStepInfo advance_fluid(double dt);

  const dem::System& system() const { return system_; }
  const cfd::FluidSolver& fluid() const { return *solver_; }
  cfd::FluidSolver& fluid() { return *solver_; }
  const SolidCoverage& coverage() const { return coverage_; }
  // The solid fraction of every cell ([k][j][i], x fastest) with the grains where they are now:
  // recomputes the coverage (which the next fluid step recomputes anyway), for output.
  const std::vector<double>& current_solid_fractions();
  const CouplingOptions& options() const { return options_; }
  // The fluid's settings in use (scene.fluid with coupling.cells_per_diameter applied).
  const cfd::FluidOptions& fluid_options() const { return fluid_options_; }
  // The load of the last fluid step, per grain (empty before the first).
  const std::vector<GrainLoad>& loads() const { return loads_; }
  double time() const { return time_; }  // s

  // A checkpoint's share of the coupling: the fluid's state, the grains' velocities at the last
  // fluid step (the rigid internal-inertia term's memory), its length, the time and step count,
  // and each grain's held fluid load (external force and torque). restore_state continues to the
  // same bits (SchemaError for a checkpoint of another grain count).
  // Distributed: collective, the group on rank 0 and nullptr on the others.
  void save_state(const h5::Group& g) const { save_state(&g); }
  void save_state(const h5::Group* g) const;
  void restore_state(const h5::Group& g);
  std::int64_t step_count() const { return steps_; }
  // Wall time (s, this rank, since construction) in the rigid-velocity impositions of the fluid
  // stages (the distributed gather of the covered faces included), and in the loads after them.
  double seconds_imposition() const { return seconds_imposition_; }
  double seconds_loads() const { return seconds_loads_; }

 private:
  void init(cfd::FluidDistribution distribution);
  void check_grains_in_box() const;
  // The momentum per unit ρ_f (force) and its moment (torque) that a rigid velocity change dv,
  // dw of grain g gives the faces the imposition holds for it (InternalInertia::kRigid), and, when
  // asked, the held volume per velocity component (m³: Σ w V_cell over the faces of each axis).
  HydrodynamicLoad held_momentum(std::size_t g, const Eigen::Vector3d& dv, const Eigen::Vector3d& dw,
                                 Eigen::Vector3d* held_volume = nullptr) const;
  // I and its moment for every grain from the solver's current velocity, on the current coverage.
  void fluid_momentum(std::vector<Eigen::Vector3d>& momentum, std::vector<Eigen::Vector3d>& angular) const;
  double max_grain_courant(double dt, std::size_t* grain) const;

  dem::System& system_;
  CouplingOptions options_;
  cfd::FluidOptions fluid_options_;  // as given, with cells_per_diameter applied
  std::unique_ptr<cfd::FluidSolver> solver_;
  SolidCoverage coverage_;
  InterpolatedImposition interpolated_;  // Imposition::kInterpolated
  std::vector<MomentumExchange> stage_exchange_;  // Σ over the stages of the current fluid step
  std::vector<GrainLoad> loads_;
  double h_min_ = 0;
  // The grains' velocities and angular velocities at the start of the last fluid step, and its
  // length (InternalInertia::kRigid).
  std::vector<Eigen::Vector3d> last_velocity_, last_angular_velocity_;
  double last_dt_ = 0;
  double time_ = 0;
  std::int64_t steps_ = 0;
  double seconds_imposition_ = 0, seconds_loads_ = 0;
};

}  // namespace idem::coupling
