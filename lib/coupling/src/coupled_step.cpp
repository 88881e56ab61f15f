// The coupled CFD-iDEM time step (paper §2.3, eqs. 20–33); the header derives the load and its
// stability bound. This file says why the steps are ordered and checked as they are.
#include "idem/coupling/coupled_step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/timer.hpp"
#include "idem/coupling/rigid_velocity.hpp"
#include "idem/dem/timestep.hpp"

namespace idem::coupling {

using config::Range;
using config::Section;

// ------------------------------------------------------------------------------ options

const config::Choices<CouplingOptions::InternalInertia>& internal_inertias() {
  using I = CouplingOptions::InternalInertia;
  static const config::Choices<I> table{
      {I::kRigid, "rigid", "rho_f V dv/dt, Uhlmann 2005"},
      {I::kFluid, "fluid", "the sum over its faces, Kempe & Froehlich 2012: wrong at Re of the hundreds"},
      {I::kOff, "off", "none"},
  };
  return table;
}

const config::OptionTable<CouplingOptions>& CouplingOptions::options() {
  using O = CouplingOptions;
  static const config::OptionTable<O> table{
      {
          {"cells_per_diameter", &O::cells_per_diameter,
           {"", Range::positive(),
            "fluid cells per mean grain diameter, replacing scene.fluid.cells; auto: scene.fluid.cells as given"}},
          {"dem_substeps", &O::dem_substeps,
           {"", Range::closed(1, 1e6), "DEM steps per fluid step (the fluid step is this many DEM steps); auto: as many as fit in the coupled stable step"}},
          config::choice("imposition", &O::imposition, impositions(),
                         {"", {}, "how the covered faces take the grain's rigid velocity"}),
          {"threshold", &O::threshold,
           {"", Range::open_closed(0, 1), "imposition threshold: faces whose control volume is at least this solid move "
                                          "with the grain (0.15: drag and torque within 3 % at 4 and 8 cells per d)"}},
          {"subtract_shell_added_mass", &O::subtract_shell_added_mass,
           {"", {}, "rigid inertia form: give back the potential added mass of the held shell beyond the grain's volume"}},
          {"forcing_iterations", &O::forcing_iterations,
           {"", Range::closed(1, 10), "imposition and projection passes per RK stage (2 or more: multi-direct forcing)"}},
          config::choice("internal_inertia", &O::internal_inertia, internal_inertias(),
                         {"", {}, "rho_f d/dt of the fluid momentum inside each grain"}),
          {"grain_courant", &O::grain_courant,
           {"cells", Range::open_closed(0, 1), "automatic fluid step: a grain surface moves at most this far per step"}},
          {"response_fraction", &O::response_fraction,
           {"", Range::open_closed(0, 1), "automatic fluid step: at most this fraction of a grain's Stokes response time"}},
          {"grain_courant_limit", &O::grain_courant_limit,
           {"cells", Range::positive(), "stop (exit 3) when a grain surface moves farther in one fluid step"}},
          {"min_density_ratio", &O::min_density_ratio,
           {"", Range::positive(), "grains with rho_s/rho_f below this (plus 1 with internal_inertia: off) are refused"}},
          {"max_load_ratio", &O::max_load_ratio,
           {"", Range::positive(), "stop (exit 3) when a grain's hydrodynamic force exceeds this many times its weight"}},
          {"fluid_output_interval", &O::fluid_output_interval,
           {"s", Range::positive(), "time between fluid snapshots of a wet run; auto: 50 frames over the run, no closer than simulate.output_interval"}},
          {"tank_length", &O::tank_length,
           {"d", Range::closed(1, 1e4), "assembly without scene.fluid.box: tank length along x from the back wall"}},
          {"tank_headroom", &O::tank_headroom,
           {"d", Range::closed(0, 1e4), "assembly without scene.fluid.box: water above the top of the column"}},
          config::section("solid_fraction", &O::solid_fraction, SolidFractionOptions::options(),
                          "the grains' solid fraction in the fluid cells (sub-cubes, 8-corner rule)"),
      },
      {
          {"grain_courant", [](const O& o) -> std::string {
             if (o.grain_courant <= o.grain_courant_limit) return "";
             return cat(o.grain_courant, " cells per step exceeds grain_courant_limit ", o.grain_courant_limit,
                        ": every automatic step would stop the run");
           }},
      }};
  return table;
}

void CouplingOptions::read(Section& root) {
  Section s = root.section("coupling", "the resolved CFD-iDEM coupling of a wet run (grains in scene.fluid)");
  options().read(s, *this);
}

void CouplingOptions::check() const { options().check(*this, "coupling"); }

double mean_equivalent_diameter(const dem::System& system) {
  double sum = 0;
  for (const dem::Grain& g : system.grains) {
    if (g.shape < 0 || static_cast<std::size_t>(g.shape) >= system.shapes.size())
      throw ConfigError(cat("coupling: a grain refers to shape ", g.shape, " of ", system.shapes.size()));
    sum += system.shapes[g.shape].equivalent_diameter;
  }
  return system.grains.empty() ? 0.0 : sum / system.grains.size();
}

void apply_cells_per_diameter(cfd::FluidOptions& fluid, const dem::System& system, double cells_per_diameter) {
  const config::Spec& spec = CouplingOptions::options().spec("cells_per_diameter");
  if (!spec.range.contains(cells_per_diameter))
    throw ConfigError(cat("coupling.cells_per_diameter: ", config::out_of_range(cells_per_diameter, spec)));
  const double d = mean_equivalent_diameter(system);
  if (!(d > 0))
    throw ConfigError("coupling.cells_per_diameter: the grains have no positive equivalent diameter to scale the grid by");
  for (int a = 0; a < 3; ++a) {
    const double n = std::round((fluid.grid.hi[a] - fluid.grid.lo[a]) * cells_per_diameter / d);
    fluid.grid.cells[a] = static_cast<int>(std::clamp(n, 2.0, 1.0e6));
  }
}

// ------------------------------------------------------------------------------ the step

namespace {

cfd::FluidOptions resolved_fluid(const cfd::FluidOptions& fluid, const dem::System& system, const CouplingOptions& o) {
  o.check();
  cfd::FluidOptions out = fluid;
  if (o.cells_per_diameter) apply_cells_per_diameter(out, system, *o.cells_per_diameter);
  out.check();
  return out;
}

const char* kAxis = "xyz";

}  // namespace

FluidCoupling::FluidCoupling(dem::System& system, const cfd::FluidOptions& fluid, const CouplingOptions& options,
                             cfd::FluidDistribution distribution)
    : system_(system),
      options_(options),
      fluid_options_(resolved_fluid(fluid, system, options)),
      coverage_(fluid_options_.grid, options.solid_fraction) {
  init(distribution);
}

FluidCoupling::~FluidCoupling() = default;

void FluidCoupling::init(cfd::FluidDistribution distribution) {
  const cfd::Grid& grid = fluid_options_.grid;
  for (int a = 0; a < 3; ++a)
    if (fluid_options_.gravity[a] != system_.gravity[a])
      throw ConfigError(cat("coupling: the fluid's gravity (", fluid_options_.gravity[0], ", ", fluid_options_.gravity[1],
                            ", ", fluid_options_.gravity[2], ") m/s² is not the grains' (", system_.gravity.transpose(),
                            ") m/s²: the hydrostatic split and the buoyancy need one gravity"));
  const double rho_f = fluid_options_.density;
  const bool inertia_on = options_.internal_inertia != CouplingOptions::InternalInertia::kOff;
  const double bound = options_.min_density_ratio + (inertia_on ? 0.0 : 1.0);
  for (std::size_t g = 0; g < system_.grains.size(); ++g) {
    const dem::Grain& grain = system_.grains[g];
    if (grain.shape < 0 || static_cast<std::size_t>(grain.shape) >= system_.shapes.size())
      throw ConfigError(cat("coupling: grain ", g, " refers to shape ", grain.shape, " of ", system_.shapes.size()));
    const dem::Shape& shape = system_.shapes[grain.shape];
    if (!(grain.mass > 0) || !(shape.volume > 0))
      throw ConfigError(cat("coupling: grain ", g, " has mass ", grain.mass, " kg and volume ", shape.volume,
                            " m³ (assign_mass_properties first)"));
    for (int a = 0; a < 3; ++a)
      if (!(grain.position[a] >= grid.lo[a] && grain.position[a] <= grid.hi[a]))
        throw ConfigError(cat("coupling: grain ", g, " has its centre at ", kAxis[a], " = ", grain.position[a],
                              " m, outside the fluid box [", grid.lo[a], ", ", grid.hi[a], "] m"));
    if (grain.fixed) continue;
    const double ratio = grain.mass / shape.volume / rho_f;
    if (ratio < bound)
      throw NumericalError(cat(
          "coupling: grain ", g, " has density ratio ρ_s/ρ_f = ", ratio, ", below ", bound,
          ": the explicit coupling applies the fluid's added mass one step late, which grows as (C_m ρ_f/ρ_s)^n and is "
          "unstable below ρ_s/ρ_f ≈ C_m (0.5 for a sphere, more for flat grains)",
          inertia_on ? "" : ", and by one more without the internal-fluid inertia term (coupling.internal_inertia)",
          "; lower coupling.min_density_ratio only for compact grains"));
  }
  h_min_ = std::min({grid.spacing(0), grid.spacing(1), grid.spacing(2)});

  for (auto& g : system_.grains) g.update_derived();

  solver_ = std::make_unique<cfd::FluidSolver>(fluid_options_, distribution);
  if (solver_->distributed()) {
    coverage_.set_shared(true);  // every grain's coverage on every rank, each computed on one
    if (options_.imposition == Imposition::kInterpolated)
      throw ConfigError(cat("coupling.imposition: interpolated has no distributed form yet (it reads the fluid around "
                            "each grain); over ", solver_->ranks(), " MPI ranks use threshold or blend, or one rank"));
    if (options_.internal_inertia == CouplingOptions::InternalInertia::kFluid)
      throw ConfigError(cat("coupling.internal_inertia: fluid has no distributed form yet (it sums the fluid on each "
                            "grain's faces); over ", solver_->ranks(), " MPI ranks use rigid or off, or one rank"));
  }
  // Every stage of the RK3 step imposes the grains' velocity between its prediction and its
  // projection, and the momentum each imposition gives the fluid adds to the step's exchange.
  solver_->set_velocity_constraint([this](cfd::FluidSolver& solver, double) {
    const Timer timer;
    for (int pass = 0; pass < options_.forcing_iterations; ++pass) {
      // Multi-direct forcing (Luo et al. 2007; Kempe & Fröhlich 2012): a projection between
      // passes, so that the stage's own projection starts from a field that already nearly
      // satisfies both the rigid motion and continuity.
      if (pass > 0) solver.project();
      const std::vector<MomentumExchange> ex = options_.imposition == Imposition::kInterpolated
                                                   ? interpolated_.impose(system_, solver)
                                                   : impose_rigid_velocity(coverage_, system_, solver, options_.imposition,
                                                                           options_.threshold);
      for (std::size_t g = 0; g < ex.size(); ++g) {
        stage_exchange_[g].momentum += ex[g].momentum;
        stage_exchange_[g].angular_momentum += ex[g].angular_momentum;
      }
    }
    seconds_imposition_ += timer.seconds();
  });
}

void FluidCoupling::check_grains_in_box() const {
  const cfd::Grid& grid = fluid_options_.grid;
  for (std::size_t g = 0; g < system_.grains.size(); ++g) {
    const dem::Grain& grain = system_.grains[g];
    if (!grain.position.allFinite() || !grain.velocity.allFinite() || !grain.angular_velocity.allFinite())
      throw NumericalError(cat("coupling: grain ", g, " has a non-finite state (position ", grain.position.transpose(),
                               " m, velocity ", grain.velocity.transpose(), " m/s, angular velocity ",
                               grain.angular_velocity.transpose(), " rad/s)"));
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) {
        const double edge = side == 0 ? grid.lo[a] : grid.hi[a];
        const bool out = side == 0 ? grain.position[a] < edge : grain.position[a] > edge;
        if (out)
          throw NumericalError(cat("coupling: grain ", g, " left the fluid box through face ", cfd::face_name(cfd::face_index(a, side)),
                                   " (its centre at ", kAxis[a], " = ", grain.position[a], " m, the box ends at ", edge,
                                   " m): no DEM wall holds it there, or the contact step is too large for its speed (",
                                   grain.velocity.norm(), " m/s)"));
      }
  }
}

double FluidCoupling::max_grain_courant(double dt, std::size_t* worst) const {
  double m = 0;
  for (std::size_t g = 0; g < system_.grains.size(); ++g) {
    const dem::Grain& grain = system_.grains[g];
    const double speed = grain.velocity.norm() + grain.angular_velocity.norm() * system_.shapes[grain.shape].bounding_radius();
    const double c = speed * dt / h_min_;
    if (c > m || !std::isfinite(c)) {
      m = c;
      if (worst) *worst = g;
      if (!std::isfinite(c)) break;
    }
  }
  return m;
}

double FluidCoupling::stable_time_step() const {
  double dt = solver_->stable_time_step();
  const double rho_f = fluid_options_.density;
  const double g = system_.gravity.norm();
  const double nu = fluid_options_.kinematic_viscosity;
  for (const dem::Grain& grain : system_.grains) {
    if (grain.fixed) continue;
    const dem::Shape& shape = system_.shapes[grain.shape];
    const double speed = grain.velocity.norm() + grain.angular_velocity.norm() * shape.bounding_radius();
    if (speed > 0) dt = std::min(dt, options_.grain_courant * h_min_ / speed);
    const double ratio = grain.mass / (rho_f * shape.volume);
    const double a = std::fabs(1.0 - 1.0 / ratio) * g;
    if (a > 0) dt = std::min(dt, std::sqrt(2.0 * options_.grain_courant * h_min_ / a));
    const double d = shape.equivalent_diameter;
    if (d > 0) dt = std::min(dt, options_.response_fraction * (ratio + 0.5) * d * d / (18.0 * nu));
  }
  return dt;
}

namespace {

// Σ over grain g's held faces (weight w > 0 by `options`' rule) of w V_cell u_f e_a(f), per unit
// ρ_f, and its moment about `centre`; u_f = face_value(f, x_f) is the face's velocity component.
// With `held_volume`, also Σ w V_cell per component (m³).
template <class FaceValue>
HydrodynamicLoad held_sum(const SolidCoverage& coverage, const CouplingOptions& options, std::size_t g,
                          const Eigen::Vector3d& centre, const FaceValue& face_value,
                          Eigen::Vector3d* held_volume = nullptr) {
  const cfd::Grid& grid = coverage.grid();
  const double volume = grid.cell_volume();
  if (held_volume) held_volume->setZero();
  HydrodynamicLoad out;
  for (const FaceFraction& f : coverage.grain(g).faces) {
    const double w = imposition_weight(options.imposition, f.fraction,
                                       coverage.face_sum(f.axis, f.face[0], f.face[1], f.face[2]), options.threshold);
    if (w == 0) continue;
    if (held_volume) (*held_volume)[f.axis] += w * volume;
    const Eigen::Vector3d x = face_position(grid, f.axis, f.face);
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[f.axis] = w * volume * face_value(f, x);
    out.force += e;
    out.torque += (x - centre).cross(e);
  }
  return out;
}

}  // namespace

void FluidCoupling::fluid_momentum(std::vector<Eigen::Vector3d>& momentum, std::vector<Eigen::Vector3d>& angular) const {
  const std::size_t n = system_.grains.size();
  momentum.resize(n);
  angular.resize(n);
  for (std::size_t g = 0; g < n; ++g) {
    const HydrodynamicLoad sum =
        held_sum(coverage_, options_, g, system_.grains[g].position, [&](const FaceFraction& f, const Eigen::Vector3d&) {
          return solver_->velocity(f.axis)(f.face[0], f.face[1], f.face[2]);
        });
    momentum[g] = sum.force;
    angular[g] = sum.torque;
  }
}

HydrodynamicLoad FluidCoupling::held_momentum(std::size_t g, const Eigen::Vector3d& dv, const Eigen::Vector3d& dw,
                                            Eigen::Vector3d* held_volume) const {
  const Eigen::Vector3d& centre = system_.grains[g].position;
  return held_sum(
      coverage_, options_, g, centre,
      [&](const FaceFraction& f, const Eigen::Vector3d& x) { return (dv + dw.cross(x - centre))[f.axis]; }, held_volume);
}

FluidStepInfo FluidCoupling::advance_fluid(double dt) {
  FluidStepInfo info;
  info.dt = dt;
  try {
    if (!(dt > 0) || !std::isfinite(dt))
      throw NumericalError(cat("coupling: the fluid step ", dt, " s is not positive and finite"));
    check_grains_in_box();
    std::size_t worst = 0;
    info.max_grain_courant = max_grain_courant(dt, &worst);
    if (!(info.max_grain_courant <= options_.grain_courant_limit)) {
      const dem::Grain& grain = system_.grains[worst];
      throw NumericalError(cat(
          "coupling: grain ", worst, " would move ", info.max_grain_courant, " cells in one fluid step of ", dt,
          " s (|v| = ", grain.velocity.norm(), " m/s, |ω| = ", grain.angular_velocity.norm(),
          " rad/s; coupling.grain_courant_limit ", options_.grain_courant_limit,
          "): the coupling is going unstable (a density ratio near the added-mass bound, or contacts too stiff for the "
          "DEM step) or the fluid step is too large; use time_step: auto or a smaller step"));
    }

    Timer timer;
    coverage_.update(system_);
    if (options_.imposition == Imposition::kInterpolated) interpolated_.prepare(coverage_, system_);
    for (const GrainCoverage& c : coverage_.grains()) info.covered_cells += c.cells.size();
    info.seconds_coverage = timer.seconds();

    timer.restart();
    const bool fluid_form = options_.internal_inertia == CouplingOptions::InternalInertia::kFluid;
    const bool rigid_form = options_.internal_inertia == CouplingOptions::InternalInertia::kRigid;
    std::vector<Eigen::Vector3d> p0, l0, p1, l1;
    if (fluid_form) fluid_momentum(p0, l0);
    stage_exchange_.assign(system_.grains.size(), MomentumExchange{});
    info.fluid = solver_->step(dt);
    if (fluid_form) fluid_momentum(p1, l1);
    // The rigid form: each grain's velocity and angular velocity now against the last step's.
    const std::size_t n = system_.grains.size();
    std::vector<Eigen::Vector3d> v_now, w_now;
    if (rigid_form) {
      v_now.resize(n);
      w_now.resize(n);
      for (std::size_t g = 0; g < n; ++g) {
        v_now[g] = system_.grains[g].velocity;
        w_now[g] = system_.grains[g].angular_velocity;
      }
    }
    const bool have_last = rigid_form && last_velocity_.size() == n && last_dt_ > 0;

    const Timer load_timer;
    const std::vector<HydrodynamicLoad> exchange = exchange_loads(stage_exchange_, dt);
    const double rho_f = fluid_options_.density;
    loads_.assign(system_.grains.size(), GrainLoad{});
    for (std::size_t g = 0; g < system_.grains.size(); ++g) {
      dem::Grain& grain = system_.grains[g];
      GrainLoad& load = loads_[g];
      load.exchange = exchange[g];
      if (fluid_form) {
        load.inertia.force = rho_f * (p1[g] - p0[g]) / dt;
        load.inertia.torque = rho_f * (l1[g] - l0[g]) / dt;
      } else if (have_last && !grain.fixed) {
        const Eigen::Vector3d dv = v_now[g] - last_velocity_[g];
        Eigen::Vector3d held_volume;
        const HydrodynamicLoad held = held_momentum(g, dv, w_now[g] - last_angular_velocity_[g], &held_volume);
        load.inertia.force = rho_f * held.force / last_dt_;
        load.inertia.torque = rho_f * held.torque / last_dt_;
        if (options_.subtract_shell_added_mass) {
          // The held region exceeds the grain by a shell (threshold < ½); its impulsive (potential-
          // flow) added mass, ½ ρ_f (V_held − V) per unit acceleration, is the discretisation's,
          // not the grain's: given back here (CouplingOptions::subtract_shell_added_mass).
          const Eigen::Vector3d excess =
              (held_volume.array() - system_.shapes[grain.shape].volume).matrix().cwiseProduct(dv);
          load.inertia.force += 0.5 * rho_f * excess / last_dt_;
        }
      }
      // (ρ_f V) g, the same product as the weight m g = (ρ_s V) g, so that they cancel exactly
      // when ρ_s = ρ_f.
      load.buoyancy.force = -(rho_f * system_.shapes[grain.shape].volume) * system_.gravity;
      const HydrodynamicLoad total = load.total();
      if (!total.force.allFinite() || !total.torque.allFinite())
        throw NumericalError(cat("coupling: the hydrodynamic load on grain ", g, " is not finite (exchange ",
                                 load.exchange.force.transpose(), " N, internal inertia ", load.inertia.force.transpose(),
                                 " N): the fluid around it blew up"));
      const double weight = grain.mass * system_.gravity.norm();
      if (weight > 0 && total.force.norm() > options_.max_load_ratio * weight)
        throw NumericalError(cat("coupling: the hydrodynamic force on grain ", g, " is ", total.force.norm(), " N, ",
                                 total.force.norm() / weight, " times its weight (coupling.max_load_ratio ",
                                 options_.max_load_ratio, "): the explicit coupling is unstable, most likely the "
                                 "added-mass lag of a light grain (ρ_s/ρ_f = ", grain.mass / (rho_f * system_.shapes[grain.shape].volume),
                                 ", imposition ", imposition_name(options_.imposition),
                                 "), or a fluid step far too large for the grain's response time"));
      grain.external_force = total.force;
      grain.external_torque = total.torque;
    }
    if (rigid_form) {
      last_velocity_ = std::move(v_now);
      last_angular_velocity_ = std::move(w_now);
      last_dt_ = dt;
    }
    seconds_loads_ += load_timer.seconds();
    info.seconds_fluid = timer.seconds();
    ++steps_;
    time_ = solver_->time();
  } catch (const NumericalError& e) {
    throw NumericalError(cat("coupling: step ", steps_, " (t = ", time_, " s, Δt = ", dt, " s): ", e.what()));
  }
  return info;
}

const std::vector<double>& FluidCoupling::current_solid_fractions() {
  coverage_.update(system_);
  return coverage_.cell_fractions();
}

namespace {
std::vector<std::array<double, 3>> rows_of(const std::vector<Eigen::Vector3d>& v) {
  std::vector<std::array<double, 3>> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = {v[i].x(), v[i].y(), v[i].z()};
  return out;
}
std::vector<Eigen::Vector3d> vectors_of(const std::vector<std::array<double, 3>>& rows) {
  std::vector<Eigen::Vector3d> out(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) out[i] = {rows[i][0], rows[i][1], rows[i][2]};
  return out;
}
}  // namespace

void FluidCoupling::save_state(const h5::Group* gp) const {
  if (!gp) {  // another rank of a distributed fluid: its share of the gather
    solver_->save_state(nullptr);
    return;
  }
  const h5::Group& g = *gp;
  const h5::Group fluid = g.require_group("fluid");
  solver_->save_state(&fluid);
  g.write("last_velocity", rows_of(last_velocity_));
  g.write("last_angular_velocity", rows_of(last_angular_velocity_));
  std::vector<Eigen::Vector3d> f, t;
  for (const auto& grain : system_.grains) {
    f.push_back(grain.external_force);
    t.push_back(grain.external_torque);
  }
  g.write("external_force", rows_of(f));
  g.write("external_torque", rows_of(t));
  g.set_attr("last_dt", last_dt_);
  g.set_attr("time", time_);
  g.set_attr("steps", static_cast<long>(steps_));
}

void FluidCoupling::restore_state(const h5::Group& g) {
  const std::size_t n = system_.grains.size();
  const auto f = vectors_of(g.read_rows<double, 3>("external_force"));
  const auto t = vectors_of(g.read_rows<double, 3>("external_torque"));
  if (f.size() != n || t.size() != n)
    throw SchemaError(cat(g.where(), ": loads of ", f.size(), " grains, the run has ", n));
  solver_->restore_state(g.group("fluid"));
  last_velocity_ = vectors_of(g.read_rows<double, 3>("last_velocity"));
  last_angular_velocity_ = vectors_of(g.read_rows<double, 3>("last_angular_velocity"));
  for (std::size_t i = 0; i < n; ++i) {
    system_.grains[i].external_force = f[i];
    system_.grains[i].external_torque = t[i];
  }
  last_dt_ = g.attr_double("last_dt");
  time_ = g.attr_double("time");
  steps_ = static_cast<std::int64_t>(g.attr_double("steps"));
}

}  // namespace idem::coupling
