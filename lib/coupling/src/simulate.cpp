#include "idem/coupling/simulate.hpp"

#include <filesystem>
#include <optional>

#include "idem/cfd/output.hpp"
#include "idem/cfd/run.hpp"
#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/strings.hpp"
#include "idem/coupling/wet_run.hpp"
#include "idem/dem/domain.hpp"
#include "idem/io/assembly_file.hpp"
#include "idem/io/tool.hpp"

namespace idem::coupling {

namespace fs = std::filesystem;

void SimulateOptions::read(config::Section& root) {
  time.read(root);
  dem.read(root);
  scene.read(root);
  config::Section sc = root.section("scene");
  wet = fluid.read(sc, /*grid_optional=*/true);
  fluid.gravity = scene.gravity;
  coupling.read(root);
  if (wet && fluid.has_box && fluid.has_cells) fluid.check();
}

namespace {

dem::TimeSettings time_settings(const cfd::SimulateOptions& t) {
  dem::TimeSettings out;
  out.end_time = t.end_time;
  out.time_step = t.time_step;
  out.output_interval = t.output_interval;
  return out;
}

// The fluid's box, when left out, from an assembly's tank; the cells, when left out, come from
// coupling.cells_per_diameter, which the coupled step applies (and then checks the whole).
void complete_grid(cfd::FluidOptions& fluid, dem::System& system, const CouplingOptions& coupling, bool assembly) {
  if (!fluid.has_box) {
    if (!assembly)
      throw ConfigError("scene.fluid.box: required for a scene (only an assembly's column can size the tank itself)");
    tank_box(fluid, system, coupling);
  }
  if (!fluid.has_cells && !coupling.cells_per_diameter)
    throw ConfigError("scene.fluid.cells: required unless coupling.cells_per_diameter sizes the grid");
}

// Under mpirun with several ranks, the grains' decomposition (dem/domain.hpp) with the run's
// settings; none on one rank.
std::optional<dem::Domain> make_domain(const dem::System& system, const SimulateOptions& o, io::Context& ctx) {
  std::optional<dem::Domain> domain;
  if (ctx.mpi().size() > 1) {
    domain.emplace(static_cast<int>(system.grains.size()));
    domain->rebalance_tolerance = o.dem.rebalance_tolerance;
    for (int a = 0; a < 3; ++a) domain->cut_axes[a] = o.dem.decomposition_axes.find("xyz"[a]) != std::string::npos;
  }
  return domain;
}

void run_wet_tool(dem::System& system, const SimulateOptions& o, io::Context& ctx, const dem::RunMetadata& meta,
                  bool assembly) {
  WetRunSettings s;
  s.time = time_settings(o.time);
  s.dem = o.dem;
  s.fluid = o.fluid;
  s.coupling = o.coupling;
  complete_grid(s.fluid, system, s.coupling, assembly);
  WetCheckpoints checkpoints;
  checkpoints.path = fs::path(ctx.output()).replace_extension(".checkpoint.h5").string();
  checkpoints.config_text = ctx.config().resolved_yaml(false);
  checkpoints.restart = ctx.args().get("restart");
  // Under mpirun with several ranks: the grains in blocks, the fluid in z-slabs (wet_run.hpp).
  std::optional<dem::Domain> domain = make_domain(system, o, ctx);
  const WetRunSummary sum = run_wet(system, s, ctx.output(), ctx.file_info(cfd::kRunSchema, cfd::kRunSchemaVersion), meta,
                                    checkpoints, domain ? &*domain : nullptr);
  log::info("wrote ", ctx.output(), " (+ .xdmf): ", sum.dem.frames, " grain frames, ", sum.fluid_frames, " fluid frames; ",
            sum.fluid_steps, " fluid steps (", sum.mean_substeps, " DEM steps each) in ", format_duration(sum.dem.wall_seconds),
            " (coverage ", format_duration(sum.seconds_coverage), ", fluid ", format_duration(sum.seconds_fluid),
            "); deepest overlap ", sum.dem.max_overlap, " m");
}

void run_dry(dem::System& system, const SimulateOptions& o, io::Context& ctx, const dem::RunMetadata& meta) {
  const std::string output = ctx.output();
  const std::string checkpoint = fs::path(output).replace_extension(".checkpoint.h5").string();
  const std::string config_text = ctx.config().resolved_yaml(false);
  dem::Runner runner(system, time_settings(o.time), o.dem);
  size_t nodes = 0;
  for (const auto& g : system.grains) nodes += system.shapes[g.shape].nodes.size();
  log::info("dry iDEM: ", system.grains.size(), " grains (", system.shapes.size(), " shapes, ", nodes, " nodes), ",
            system.walls.size(), " walls; time step ", runner.time_step(), " s (critical ", runner.critical_step(),
            " s), ", o.time.end_time, " s simulated");
  // Under mpirun with several ranks the grains are decomposed into blocks (dem/domain.hpp).
  std::optional<dem::Domain> domain = make_domain(system, o, ctx);
  if (domain) {
    runner.set_domain(&*domain);
    log::info("decomposed over ", domain->size(), " MPI ranks in blocks (bisection cuts ", domain->describe_cuts(),
              "; re-cut when a rank's work exceeds ", 100 * (1 + domain->rebalance_tolerance), " % of the mean)");
  }
  const std::string restart = ctx.args().get("restart");
  if (!restart.empty()) runner.restore(restart, config_text);
  const dem::RunSummary sum = runner.run(checkpoint, config_text);
  if (domain) {
    const dem::DomainStats& ds = domain->stats();
    log::info("rank 0: ", domain->owned().size(), " grains owned, ", domain->ghosts(), " ghosts at the end; ",
              ds.exchanges, " exchanges (", ds.migrated, " grains left this rank, ", ds.rebalances,
              " re-cuts); halo ", format_duration(ds.seconds_halo), ", exchanges ",
              format_duration(ds.seconds_exchange), ", reductions ", format_duration(ds.seconds_reduce));
  }
  if (ctx.mpi().rank() != 0) return;
  runner.write(output, ctx.file_info(cfd::kRunSchema, cfd::kRunSchemaVersion), meta);
  std::error_code ec;
  if (o.dem.checkpoint_interval > 0) fs::remove(checkpoint, ec);
  log::info("wrote ", output, ": ", sum.frames, " frames, ", sum.steps, " steps in ", format_duration(sum.wall_seconds),
            " (", format_count(sum.steps * static_cast<double>(system.grains.size()) / std::max(sum.wall_seconds, 1e-9)),
            " grain-steps/s); deepest overlap ", sum.max_overlap, " m");
}

}  // namespace

void run_simulate(const SimulateOptions& o, io::Context& ctx) {
  const std::string& in = ctx.inputs()[0];
  const bool yaml = ends_with(in, ".yaml") || ends_with(in, ".yml");
  if (!yaml) {
    const io::Assembly assembly = io::read_assembly(in);
    if (o.scene.has_grains())
      throw ConfigError(cat("scene.grains: an assembly (", in, ") brings its own grains; a scene's grains are for YAML scenes"));
    const auto& g = o.scene.gravity;
    dem::System system = dem::system_from_assembly(assembly, Eigen::Vector3d(g[0], g[1], g[2]));
    log::info("assembly M", assembly.morphology, ": mean sphericity ", assembly.mean_sphericity, ", friction ",
              assembly.material.friction);
    dem::RunMetadata meta;
    meta.morphology = assembly.morphology;
    meta.mean_sphericity = assembly.mean_sphericity;
    meta.mean_sphericity_wadell = assembly.mean_sphericity_wadell;
    meta.mean_roundness = assembly.mean_roundness;
    meta.source = in;
    if (o.wet) {
      run_wet_tool(system, o, ctx, meta, true);
    } else {
      run_dry(system, o, ctx, meta);
    }
    return;
  }
  if (o.scene.has_grains() && o.wet) {
    dem::System system = o.scene.build();
    dem::RunMetadata meta;
    meta.source = in;
    run_wet_tool(system, o, ctx, meta, false);
    return;
  }
  if (o.wet) {
    if (!o.fluid.has_box || !o.fluid.has_cells)
      throw ConfigError(cat("scene.fluid.", o.fluid.has_box ? "cells" : "box",
                            ": required for a fluid without grains (coupling.cells_per_diameter needs grains to scale by)"));
    // Under several ranks the fluid splits into z-slabs (cfd/solver.hpp).
    cfd::run_fluid(o.fluid, o.time, ctx.output(), ctx.file_info(cfd::kRunSchema, cfd::kRunSchemaVersion),
                   ctx.mpi().size() > 1 ? cfd::FluidDistribution::kSlabs : cfd::FluidDistribution::kSerial);
    return;
  }
  if (!o.scene.has_grains())
    throw ConfigError(cat(in, ": the scene has neither grains (scene.grains) nor a fluid (scene.fluid): nothing to simulate"));
  dem::System system = o.scene.build();
  dem::RunMetadata meta;
  meta.source = in;
  run_dry(system, o, ctx, meta);
}

}  // namespace idem::coupling
