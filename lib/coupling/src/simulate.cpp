#include "idem/coupling/simulate.hpp"

#include <filesystem>

#include "idem/cfd/output.hpp"
#include "idem/cfd/run.hpp"
#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/strings.hpp"
#include "idem/io/assembly_file.hpp"
#include "idem/io/tool.hpp"

namespace idem::coupling {

namespace fs = std::filesystem;

void SimulateOptions::read(config::Section& root) {
  time.read(root);
  dem.read(root);
  scene.read(root);
  config::Section sc = root.section("scene");
  wet = fluid.read(sc);
  fluid.gravity = scene.gravity;
  if (wet) fluid.check();
}

namespace {

dem::TimeSettings time_settings(const cfd::SimulateOptions& t) {
  dem::TimeSettings out;
  out.end_time = t.end_time;
  out.time_step = t.time_step;
  out.output_interval = t.output_interval;
  return out;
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
  const std::string restart = ctx.args().get("restart");
  if (!restart.empty()) runner.restore(restart, config_text);
  const dem::RunSummary sum = runner.run(checkpoint, config_text);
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
    if (o.wet) throw NotBuiltError("CFD-iDEM (grains in a fluid) is not built yet (issue #7); nothing was written");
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
    run_dry(system, o, ctx, meta);
    return;
  }
  if (o.scene.has_grains() && o.wet)
    throw NotBuiltError("CFD-iDEM (grains in a fluid) is not built yet (issue #7): this scene has grains and a fluid; "
                        "nothing was written");
  if (o.wet) {
    if (ctx.mpi().rank() != 0) return;
    cfd::run_fluid(o.fluid, o.time, ctx.output(), ctx.file_info(cfd::kRunSchema, cfd::kRunSchemaVersion));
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
