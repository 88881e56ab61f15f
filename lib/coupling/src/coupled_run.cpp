// The coupled time loop (coupled_run.hpp): a fluid step over k DEM steps, then those steps.
#include "idem/coupling/coupled_run.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

#include "idem/cfd/output.hpp"
#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/progress.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/timer.hpp"
#include "idem/dem/domain.hpp"
#include "idem/io/h5md.hpp"

namespace idem::coupling {

void tank_box(cfd::FluidOptions& fluid, dem::System& system, const CouplingOptions& options) {
  const double d = mean_equivalent_diameter(system);
  if (!(d > 0)) throw ConfigError("coupling: the assembly's grains have no positive diameter to size the tank by");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::array<double, 3> lo{-kInf, -kInf, -kInf}, hi{kInf, kInf, kInf};
  for (const dem::Wall& w : system.walls) {
    if (w.release_time >= 0 || !w.active) continue;
    for (int a = 0; a < 3; ++a) {
      if (std::fabs(std::fabs(w.normal[a]) - 1.0) > 1e-12) continue;
      if (w.normal[a] > 0) lo[a] = std::max(lo[a], w.point[a]);
      else hi[a] = std::min(hi[a], w.point[a]);
    }
  }
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(lo[a]))
      throw ConfigError(cat("scene.fluid.box: not given, and the assembly has no permanent wall facing +", "xyz"[a],
                            " to start the tank from; give scene.fluid.box"));
  if (!std::isfinite(hi[1]))
    throw ConfigError("scene.fluid.box: not given, and the assembly has no permanent wall facing -y to close the tank; "
                      "give scene.fluid.box");
  double top = lo[2], front = lo[0];
  for (const dem::Grain& g : system.grains) {
    const double r = system.shapes.at(g.shape).bounding_radius();
    top = std::max(top, g.position.z() + r);
    front = std::max(front, g.position.x() + r);
  }
  hi[0] = lo[0] + options.tank_length * d;
  if (!(hi[0] > front))
    throw ConfigError(cat("coupling.tank_length: ", options.tank_length, " diameters end the tank at x = ", hi[0],
                          " m, inside the column (its grains reach x = ", front, " m)"));
  hi[2] = top + options.tank_headroom * d;
  for (int a = 0; a < 3; ++a) {
    fluid.grid.lo[a] = lo[a];
    fluid.grid.hi[a] = hi[a];
  }
  fluid.has_box = true;
  dem::Wall end;
  end.name = "tank_end";
  end.point = Eigen::Vector3d(hi[0], 0, 0);
  end.normal = -Eigen::Vector3d::UnitX();
  system.walls.push_back(end);
  log::info("tank: x ", lo[0], " to ", hi[0], " m (", options.tank_length, " d, closed by a DEM wall), y ", lo[1], " to ",
            hi[1], " m, z ", lo[2], " to ", hi[2], " m (", options.tank_headroom, " d above the column)");
}

double output_frames(double end_time, double interval) {
  const double whole = std::floor(end_time / interval + 1e-9);
  return whole + 1 + (end_time - whole * interval > 1e-9 * interval ? 1 : 0);
}

double run_output_bytes(std::size_t grains, std::size_t cells, double end_time, double output_interval,
                        double fluid_interval) {
  const double grain_frames = output_frames(end_time, output_interval);
  const double fluid_frames = output_frames(end_time, fluid_interval);
  constexpr double kGrainBytes = (3 + 4 + 3 + 3) * sizeof(double);  // position, orientation, v, ω
  constexpr double kCellBytes = (3 + 1 + 1) * sizeof(double);       // velocity, pressure, void fraction
  return grain_frames * static_cast<double>(grains) * kGrainBytes + fluid_frames * static_cast<double>(cells) * kCellBytes;
}

CoupledRun::CoupledRun(dem::System& system, const WetRunSettings& settings, dem::Domain* domain)
    : system_(system), settings_(settings), domain_(domain), runner_(system, settings.time, settings.dem) {
  if (domain_) runner_.set_domain(domain_);
  coupling_ = std::make_unique<FluidCoupling>(system_, settings_.fluid, settings_.coupling,
                                              domain_ ? cfd::FluidDistribution::kSlabs : cfd::FluidDistribution::kSerial);
  runner_.hold_external_loads();
  runner_.set_checkpoint_part(this);
  const double end = settings_.time.end_time;
  field_interval_ = settings_.coupling.fluid_output_interval
                        ? *settings_.coupling.fluid_output_interval
                        : std::max(settings_.time.output_interval, end / CouplingOptions::kAutoFluidFrames);
}

CoupledRun::~CoupledRun() = default;

void CoupledRun::restore(const std::string& checkpoint, const std::string& config_text) {
  runner_.restore(checkpoint, config_text);
}

void CoupledRun::field_frame() {
  const std::vector<double>& solid = coupling_->current_solid_fractions();
  if (fields_) fields_->write_frame(coupling_->fluid(), &solid);
  else cfd::FluidRunWriter::take_part(coupling_->fluid());
  ++field_frames_;
  last_field_time_ = coupling_->time();
  next_field_ = (std::floor(coupling_->time() / field_interval_ + 1e-9) + 1) * field_interval_;
}

CoupledStepInfo CoupledRun::step(double max_fluid_step) {
  if (!started_) {
    runner_.start();
    started_ = true;
  }
  dem::Engine& engine = runner_.engine();
  const double dt = runner_.time_step();
  if (domain_) domain_->gather_all(system_);  // every grain's state now, on every rank
  if (recording_fields_ && engine.step_count == 0 && field_frames_ == 0) field_frame();
  std::int64_t k = 1;
  if (settings_.coupling.dem_substeps) {
    k = *settings_.coupling.dem_substeps;
  } else {
    const double stable = coupling_->stable_time_step();
    k = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(stable / dt * (1 + 1e-12))));
  }
  if (max_fluid_step < std::numeric_limits<double>::infinity())
    k = std::min(k, std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(max_fluid_step / dt * (1 + 1e-12)))));
  k = std::min(k, runner_.total_steps() - engine.step_count);
  if (k < 1) throw std::logic_error("CoupledRun::step: the run is done");
  if (settings_.coupling.dem_substeps && !warned_substeps_) {
    warned_substeps_ = true;
    const double stable = coupling_->stable_time_step();
    if (static_cast<double>(k) * dt > stable)
      log::warn("coupling.dem_substeps = ", k, " makes the fluid step ", static_cast<double>(k) * dt,
                " s, beyond the coupled stable step ", stable, " s now (fluid CFL and diffusion, grain Courant number, "
                "response time); 'auto' keeps within it");
  }
  CoupledStepInfo info;
  static_cast<FluidStepInfo&>(info) = coupling_->advance_fluid(static_cast<double>(k) * dt);
  seconds_coverage_ += info.seconds_coverage;
  seconds_fluid_ += info.seconds_fluid;
  ++fluid_steps_;
  substeps_total_ += k;
  // A snapshot once the fluid has passed the next output time (the fluid at the end of this
  // step, the grains where they are at its start: they lag it by at most one fluid step).
  if (recording_fields_ && coupling_->time() >= next_field_ - 1e-12 * field_interval_) field_frame();
  const Timer timer;
  for (std::int64_t n = 0; n < k; ++n) runner_.advance();
  info.dem_substeps = static_cast<int>(k);
  info.dem_dt = dt;
  info.seconds_dem = timer.seconds();
  return info;
}

void CoupledRun::save(const h5::Group* gp) const {
  if (!gp) {  // a rank other than 0: its share of the fluid's gather
    coupling_->save_state(nullptr);
    return;
  }
  const h5::Group& g = *gp;
  coupling_->save_state(g.require_group("step"));
  if (fields_) fields_->save_frames(g.require_group("fluid_frames"));
  g.set_attr("field_frames", static_cast<long>(field_frames_));
  g.set_attr("last_field_time", last_field_time_);
  g.set_attr("substeps_total", static_cast<long>(substeps_total_));
  g.set_attr("fluid_steps", fluid_steps_);
  g.set_attr("next_field", next_field_);
  g.set_attr("seconds_coverage", seconds_coverage_);
  g.set_attr("seconds_fluid", seconds_fluid_);
}

void CoupledRun::restore(const h5::Group& g) {
  coupling_->restore_state(g.group("step"));
  if (fields_) {
    if (!g.has("fluid_frames"))
      throw SchemaError(cat(g.where(), ": the checkpoint holds no fluid frames (it was written by a loop without output)"));
    fields_->restore_frames(g.group("fluid_frames"));
  }
  field_frames_ = static_cast<int>(g.attr_double("field_frames"));
  last_field_time_ = g.attr_double("last_field_time");
  substeps_total_ = static_cast<std::int64_t>(g.attr_double("substeps_total"));
  fluid_steps_ = static_cast<long>(g.attr_double("fluid_steps"));
  next_field_ = g.attr_double("next_field");
  seconds_coverage_ = g.attr_double("seconds_coverage");
  seconds_fluid_ = g.attr_double("seconds_fluid");
}

WetRunSummary CoupledRun::run(const std::string& output, const h5::FileInfo& info, dem::RunMetadata meta,
                              const WetCheckpoints& checkpoints) {
  if (settings_.dem.checkpoint_interval > 0 && checkpoints.path.empty())
    throw std::logic_error("coupling::CoupledRun::run: checkpoint_interval without a checkpoint path");
  meta.condition = "wet";
  const bool root = !domain_ || domain_->root();
  const cfd::FluidOptions& fluid = coupling_->fluid_options();
  const cfd::Grid& grid = fluid.grid;
  const double dt = runner_.time_step();
  const double d = mean_equivalent_diameter(system_);

  WetRunSummary sum;
  sum.cells = grid.cells;
  std::size_t nodes = 0;
  for (const auto& g : system_.grains) nodes += system_.shapes[g.shape].nodes.size();
  log::info("CFD-iDEM: ", system_.grains.size(), " grains (", nodes, " nodes), ", system_.walls.size(), " walls; fluid ",
            grid.cells[0], " x ", grid.cells[1], " x ", grid.cells[2], " cells (", d / grid.spacing(0),
            " per mean diameter), ρ_f ", fluid.density, " kg/m³, ν ", fluid.kinematic_viscosity, " m²/s; DEM step ", dt,
            " s (critical ", runner_.critical_step(), " s), ",
            settings_.coupling.dem_substeps ? cat(*settings_.coupling.dem_substeps, " per fluid step")
                                            : std::string("fluid step automatic"),
            "; ", settings_.time.end_time, " s simulated");
  if (domain_)
    log::info("decomposed over ", domain_->size(), " MPI ranks: the grains in blocks (bisection cuts ",
              domain_->describe_cuts(), "), the fluid in z-slabs (rank 0: cell planes ", coupling_->fluid().plane_begin(),
              " to ", coupling_->fluid().plane_end() - 1, ")");

  // Rank 0 writes; decomposed, the other ranks take part in each frame's gathers.
  recording_fields_ = true;
  if (root) {
    writer_ = std::make_unique<io::H5mdWriter>(output, info, system_.grains.size());
    fields_ = std::make_unique<cfd::FluidRunWriter>(writer_->file(), output, grid);
  }
  if (!checkpoints.restart.empty()) restore(checkpoints.restart, checkpoints.config_text);
  runner_.start();
  started_ = true;
  Progress progress("simulate", runner_.total_steps() - runner_.engine().step_count, "steps");
  while (!done()) {
    const CoupledStepInfo step_info = step();
    // Decomposed, the interrupt is taken in the DEM's reductions on every rank at once.
    if (domain_) progress.count(step_info.dem_substeps);
    else progress.advance(step_info.dem_substeps);
    if (runner_.checkpoint_due()) runner_.save_checkpoint_now(checkpoints.path, checkpoints.config_text);
  }
  progress.finish();
  sum.dem = runner_.finish();
  // The last fluid state, unless a frame holds it (the same decision on every rank).
  if (coupling_->time() > last_field_time_ + 1e-12) field_frame();
  recording_fields_ = false;
  sum.fluid_frames = field_frames_;
  sum.fluid_steps = fluid_steps_;
  sum.seconds_coverage = seconds_coverage_;
  sum.seconds_fluid = seconds_fluid_;
  {
    const cfd::FluidTimes& t = coupling_->fluid().times();
    log::info("fluid phases", domain_ ? cat(" (rank 0 of ", domain_->size(), ")") : std::string(), ": steps ", t.step,
              " s, of which Poisson solves ", t.poisson, " s, halo exchanges ", t.halo, " s, z line solves ", t.z_lines,
              " s, reductions ", t.reduce, " s, impositions ", coupling_->seconds_imposition(), " s; loads ",
              coupling_->seconds_loads(), " s");
  }
  sum.mean_substeps = sum.fluid_steps > 0 ? static_cast<double>(substeps_total_) / sum.fluid_steps : 0.0;
  if (!root) return sum;

  runner_.write_into(*writer_, meta);
  h5::Group p = writer_->file().root().require_group("parameters/fluid");
  p.set_attr("density", fluid.density);
  p.set_attr("kinematic_viscosity", fluid.kinematic_viscosity);
  p.set_attr("cells", std::vector<long>{grid.cells[0], grid.cells[1], grid.cells[2]});
  p.set_attr("box_min", std::vector<double>{grid.lo[0], grid.lo[1], grid.lo[2]});
  p.set_attr("box_max", std::vector<double>{grid.hi[0], grid.hi[1], grid.hi[2]});
  p.set_attr("spacing", std::vector<double>{grid.spacing(0), grid.spacing(1), grid.spacing(2)});
  p.set_attr("cells_per_diameter", d / grid.spacing(0));
  p.set_attr("imposition", imposition_name(settings_.coupling.imposition));
  p.set_attr("internal_inertia", internal_inertias().name(settings_.coupling.internal_inertia));
  p.set_attr("fluid_steps", sum.fluid_steps);
  p.set_attr("mean_dem_substeps", sum.mean_substeps);
  p.set_attr("fluid_output_interval", field_interval_);
  p.set_attr("description", "the fluid of this wet run (scene.fluid with coupling.cells_per_diameter applied) and its "
                            "coupled-step statistics");
  fields_->finish();
  writer_->commit();
  fields_->write_xdmf();
  fields_.reset();
  writer_.reset();
  std::error_code ec;
  if (settings_.dem.checkpoint_interval > 0) std::filesystem::remove(checkpoints.path, ec);
  return sum;
}

}  // namespace idem::coupling
