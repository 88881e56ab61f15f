// A wet run: dem::Runner drives the DEM, the coupled step's fluid advances every k DEM steps
// (wet_run.hpp).
#include "idem/coupling/wet_run.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

#include "idem/cfd/output.hpp"
#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/strings.hpp"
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

WetRunSummary run_wet(dem::System& system, const WetRunSettings& s, const std::string& output, const h5::FileInfo& info,
                      dem::RunMetadata meta, const WetCheckpoints& checkpoints, dem::Domain* domain) {
  if (s.dem.checkpoint_interval > 0 && checkpoints.path.empty())
    throw std::logic_error("coupling::run_wet: checkpoint_interval without a checkpoint path");
  meta.condition = "wet";
  dem::Runner runner(system, s.time, s.dem);
  if (domain) runner.set_domain(domain);
  CoupledStep coupled(system, runner.engine(), s.fluid, s.coupling, s.dem,
                      domain ? cfd::FluidDistribution::kSlabs : cfd::FluidDistribution::kSerial);
  const bool root = !domain || domain->root();
  const cfd::FluidOptions& fluid = coupled.fluid_options();
  const cfd::Grid& grid = fluid.grid;
  const double dt = runner.time_step();
  const std::int64_t total_steps = static_cast<std::int64_t>(std::ceil(s.time.end_time / dt - 1e-9));
  const double field_interval = s.coupling.fluid_output_interval.value_or(s.time.output_interval);
  const double d = mean_equivalent_diameter(system);

  WetRunSummary sum;
  sum.cells = grid.cells;
  std::size_t nodes = 0;
  for (const auto& g : system.grains) nodes += system.shapes[g.shape].nodes.size();
  log::info("CFD-iDEM: ", system.grains.size(), " grains (", nodes, " nodes), ", system.walls.size(), " walls; fluid ",
            grid.cells[0], " x ", grid.cells[1], " x ", grid.cells[2], " cells (", d / grid.spacing(0),
            " per mean diameter), ρ_f ", fluid.density, " kg/m³, ν ", fluid.kinematic_viscosity, " m²/s; DEM step ", dt,
            " s (critical ", runner.critical_step(), " s), ",
            s.coupling.dem_substeps ? cat(*s.coupling.dem_substeps, " per fluid step") : std::string("fluid step automatic"),
            "; ", s.time.end_time, " s simulated");

  if (domain)
    log::info("decomposed over ", domain->size(), " MPI ranks: the grains in blocks (bisection cuts ",
              domain->describe_cuts(), "), the fluid in z-slabs (rank 0: cell planes ", coupled.fluid().plane_begin(),
              " to ", coupled.fluid().plane_end() - 1, ")");
  // Rank 0 writes; decomposed, the other ranks take part in each frame's gathers.
  std::optional<io::H5mdWriter> writer;
  std::optional<cfd::FluidRunWriter> fields;
  if (root) {
    writer.emplace(output, info, system.grains.size());
    fields.emplace(writer->file(), output, grid);
  }
  double next_field = 0, last_field_time = -1;
  int field_frames = 0;
  auto field_frame = [&] {
    const std::vector<double>& solid = coupled.current_solid_fractions();
    if (fields) fields->write_frame(coupled.fluid(), &solid);
    else cfd::FluidRunWriter::take_part(coupled.fluid());
    ++field_frames;
    last_field_time = coupled.time();
    next_field = (std::floor(coupled.time() / field_interval + 1e-9) + 1) * field_interval;
  };

  std::int64_t next_fluid = 0;  // the DEM step at which the next fluid step starts
  std::int64_t substeps_total = 0;
  auto before_step = [&](dem::Engine& engine) {
    if (engine.step_count < next_fluid) return;
    if (domain) domain->gather_all(system);  // every grain's state now, on every rank
    if (engine.step_count == 0 && field_frames == 0) field_frame();
    std::int64_t k = 1;
    if (s.coupling.dem_substeps) {
      k = *s.coupling.dem_substeps;
    } else {
      const double stable = coupled.stable_time_step();
      k = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(stable / dt * (1 + 1e-12))));
    }
    k = std::min(k, total_steps - engine.step_count);
    const CoupledStepInfo step = coupled.advance_fluid(static_cast<double>(k) * dt);
    sum.seconds_coverage += step.seconds_coverage;
    sum.seconds_fluid += step.seconds_fluid;
    ++sum.fluid_steps;
    substeps_total += k;
    next_fluid = engine.step_count + k;
    // A snapshot once the fluid has passed the next output time (the fluid at the end of this
    // step, the grains where they are at its start: they lag it by at most one fluid step).
    if (coupled.time() >= next_field - 1e-12 * field_interval) field_frame();
  };
  // Checkpoints: the loop's state beside the coupled step's and the frames so far.
  runner.save_extra = [&](const h5::Group* gp) {
    if (!gp) {  // a rank other than 0: its share of the fluid's gather
      coupled.save_state(nullptr);
      return;
    }
    const h5::Group& g = *gp;
    coupled.save_state(g.require_group("step"));
    fields->save_frames(g.require_group("fluid_frames"));
    g.set_attr("field_frames", static_cast<long>(field_frames));
    g.set_attr("last_field_time", last_field_time);
    g.set_attr("next_fluid", static_cast<long>(next_fluid));
    g.set_attr("substeps_total", static_cast<long>(substeps_total));
    g.set_attr("fluid_steps", sum.fluid_steps);
    g.set_attr("next_field", next_field);
    g.set_attr("seconds_coverage", sum.seconds_coverage);
    g.set_attr("seconds_fluid", sum.seconds_fluid);
  };
  runner.restore_extra = [&](const h5::Group& g) {
    coupled.restore_state(g.group("step"));
    if (fields) fields->restore_frames(g.group("fluid_frames"));
    if (g.has_attr("field_frames")) {
      field_frames = static_cast<int>(g.attr_double("field_frames"));
      last_field_time = g.attr_double("last_field_time");
    } else {  // a checkpoint of a serial run before these attributes: its writer knows
      if (!fields)
        throw SchemaError(cat(g.where(), ": a checkpoint from before decomposed wet runs (no field_frames): "
                                         "restart it on one rank"));
      field_frames = fields->frames();
      last_field_time = fields->last_time();
    }
    next_fluid = static_cast<std::int64_t>(g.attr_double("next_fluid"));
    substeps_total = static_cast<std::int64_t>(g.attr_double("substeps_total"));
    sum.fluid_steps = static_cast<long>(g.attr_double("fluid_steps"));
    next_field = g.attr_double("next_field");
    sum.seconds_coverage = g.attr_double("seconds_coverage");
    sum.seconds_fluid = g.attr_double("seconds_fluid");
  };
  if (!checkpoints.restart.empty()) runner.restore(checkpoints.restart, checkpoints.config_text);
  sum.dem = runner.run(checkpoints.path, checkpoints.config_text, before_step);
  // The last fluid state, unless a frame holds it (the same decision on every rank).
  if (coupled.time() > last_field_time + 1e-12) field_frame();
  sum.fluid_frames = field_frames;
  {
    const cfd::FluidTimes& t = coupled.fluid().times();
    log::info("fluid phases", domain ? cat(" (rank 0 of ", domain->size(), ")") : std::string(), ": steps ", t.step,
              " s, of which Poisson solves ", t.poisson, " s, halo exchanges ", t.halo, " s, z line solves ", t.z_lines,
              " s, reductions ", t.reduce, " s, impositions ", coupled.seconds_imposition(), " s; loads ",
              coupled.seconds_loads(), " s");
  }
  sum.mean_substeps = sum.fluid_steps > 0 ? static_cast<double>(substeps_total) / sum.fluid_steps : 0.0;
  if (!root) return sum;

  runner.write_into(*writer, meta);
  h5::Group p = writer->file().root().require_group("parameters/fluid");
  p.set_attr("density", fluid.density);
  p.set_attr("kinematic_viscosity", fluid.kinematic_viscosity);
  p.set_attr("cells", std::vector<long>{grid.cells[0], grid.cells[1], grid.cells[2]});
  p.set_attr("box_min", std::vector<double>{grid.lo[0], grid.lo[1], grid.lo[2]});
  p.set_attr("box_max", std::vector<double>{grid.hi[0], grid.hi[1], grid.hi[2]});
  p.set_attr("spacing", std::vector<double>{grid.spacing(0), grid.spacing(1), grid.spacing(2)});
  p.set_attr("cells_per_diameter", d / grid.spacing(0));
  p.set_attr("imposition", imposition_name(s.coupling.imposition));
  p.set_attr("internal_inertia", s.coupling.internal_inertia == CouplingOptions::InternalInertia::kRigid   ? "rigid"
                                 : s.coupling.internal_inertia == CouplingOptions::InternalInertia::kFluid ? "fluid"
                                                                                                            : "off");
  p.set_attr("fluid_steps", sum.fluid_steps);
  p.set_attr("mean_dem_substeps", sum.mean_substeps);
  p.set_attr("description", "the fluid of this wet run (scene.fluid with coupling.cells_per_diameter applied) and its "
                            "coupled-step statistics");
  fields->finish();
  writer->commit();
  fields->write_xdmf();
  std::error_code ec;
  if (s.dem.checkpoint_interval > 0) std::filesystem::remove(checkpoints.path, ec);
  return sum;
}

}  // namespace idem::coupling
