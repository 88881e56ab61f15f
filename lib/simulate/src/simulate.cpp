#include "idem/simulate/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "idem/cfd/output.hpp"
#include "idem/cfd/run.hpp"
#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/strings.hpp"
#include "idem/coupling/coupled_run.hpp"
#include "idem/dem/domain.hpp"
#include "idem/io/assembly_file.hpp"
#include "idem/io/schema.hpp"
#include "idem/io/tool.hpp"

namespace idem::simulate {

namespace fs = std::filesystem;
using config::Range;
using config::Section;

const char* run_kind_name(RunKind kind) {
  switch (kind) {
    case RunKind::kDry: return "dry";
    case RunKind::kFluid: return "fluid";
    case RunKind::kWet: return "wet";
    case RunKind::kAny: break;
  }
  return "any";
}

namespace {

bool is_yaml(const std::string& path) { return ends_with(path, ".yaml") || ends_with(path, ".yml"); }

// What a run of this kind is, in words, for the refusals.
std::string describe(RunKind kind, bool assembly) {
  switch (kind) {
    case RunKind::kDry: return assembly ? "a dry run of an assembly (no scene.fluid)" : "a dry run (the scene has no fluid)";
    case RunKind::kFluid: return "a fluid run (the scene has a fluid and no grains)";
    case RunKind::kWet: return assembly ? "a wet run of an assembly" : "a wet run";
    case RunKind::kAny: break;
  }
  return "this run";
}

// ConfigError for the first key the user gave in `s` other than `used`, naming where it was given.
void refuse_others(Section& s, const std::vector<std::string>& used, const std::string& why) {
  for (const std::string& k : s.user_keys())
    if (std::find(used.begin(), used.end(), k) == used.end()) s.fail(k, why);
}

// The same for a whole section of `parent`: its first given key, or the section itself.
void refuse_section(Section& parent, const std::string& name, const std::string& why) {
  if (!parent.has(name)) return;
  if (parent.is_map(name)) {
    Section s = parent.section(name);
    const std::vector<std::string> keys = s.user_keys();
    if (!keys.empty()) s.fail(keys.front(), why);
  }
  parent.fail(name, why);
}

// The scene.material keys an assembly run can override (the assembly's material has these).
const std::vector<std::string> kOverridable = {"density",         "friction",           "normal_stiffness",
                                               "shear_stiffness", "poisson_ratio",      "global_damping",
                                               "rotational_damping", "contact_law",     "normal_stiffness_per_area",
                                               "shear_stiffness_per_area"};

}  // namespace

void SimulateOptions::read(Section& root, const std::vector<std::string>& inputs) {
  assembly = inputs.size() == 1 && !is_yaml(inputs[0]);
  Section s = root.section("simulate", "time integration and output");
  Section sc = root.section("scene", "what is simulated");
  const bool has_fluid = sc.has("fluid");
  const bool has_grains = assembly || (sc.has("grains") && sc.is_list("grains") && sc.list_size("grains") > 0);
  kind = inputs.empty() ? RunKind::kAny
         : has_fluid    ? (has_grains ? RunKind::kWet : RunKind::kFluid)
                        : RunKind::kDry;
  const std::string what = describe(kind, assembly);

  s.read("end_time", time.end_time, {"s", Range::positive(), "simulated time"});
  s.read_auto("time_step", time.time_step,
              {"s", Range::positive(),
               "time step; auto: from the stability limits (the DEM's critical step; a fluid alone: cfl, diffusion_number)"});
  s.read("output_interval", time.output_interval, {"s", Range::positive(), "time between frames"});
  s.read("max_output_size", max_output_size,
         {"GB", Range::positive(), "refuse a run whose file is estimated larger than this (a guard against a run that "
                                   "would fill the disk)"});

  if (kind == RunKind::kFluid) {
    refuse_others(s, {"end_time", "time_step", "output_interval", "max_output_size"},
                  cat("a DEM setting: ", what, " has no grains, so it would not act"));
    refuse_section(root, "coupling", cat("the coupling of grains to a fluid: ", what, " has no grains to couple"));
    for (const char* key : {"material", "shapes", "walls", "wall_friction", "wall_release_time", "level_sets"})
      refuse_section(sc, key, cat("a setting of the grains: ", what, " has none, so it would not act"));
    sc.read("gravity", scene.gravity, dem::DemScene::options().spec("gravity"));
  } else {
    dem.read(root);
    if (assembly) {
      for (const char* key : {"shapes", "grains", "walls", "level_sets"})
        refuse_section(sc, key,
                       cat("an assembly (", inputs[0], ") brings its own grains, shapes and walls; scene.", key,
                           " is for YAML scenes"));
      if (sc.has("material") && sc.is_map("material")) {
        Section m = sc.section("material");
        for (const std::string& k : m.user_keys()) {
          if (std::find(kOverridable.begin(), kOverridable.end(), k) != kOverridable.end()) material_overrides.push_back(k);
        }
      }
    }
    scene.read(root);
    if (assembly && scene.material.law != dem::ContactLaw::kTraction && sc.has("material") && sc.is_map("material")) {
      Section m = sc.section("material");
      for (const char* k : {"normal_stiffness_per_area", "shear_stiffness_per_area"})
        if (m.has(k))
          m.fail(k, "a stiffness of the traction law, and this run uses the per-node law (give "
                    "scene.material.contact_law: traction with it)");
    }
  }
  if (kind == RunKind::kDry) refuse_section(root, "coupling", cat("the coupling of grains to a fluid: ", what,
                                                                  " has no fluid, so it would not act (give scene.fluid, "
                                                                  "or pass the coupling only to wet runs)"));
  if (kind == RunKind::kAny || kind == RunKind::kFluid || kind == RunKind::kWet) {
    fluid.read(sc, /*grid_optional=*/kind != RunKind::kFluid);
    fluid.gravity = scene.gravity;
  }
  if (kind == RunKind::kAny || kind == RunKind::kWet) coupling.read(root);
}

namespace {

// The fluid's box, when left out, from an assembly's tank; the cells, when left out, come from
// coupling.cells_per_diameter, which the coupled run applies (and then checks the whole).
void complete_grid(cfd::FluidOptions& fluid, dem::System& system, const coupling::CouplingOptions& coupling,
                   bool assembly) {
  if (!fluid.has_box) {
    if (!assembly)
      throw ConfigError("scene.fluid.box: required for a scene (only an assembly's column can size the tank itself)");
    coupling::tank_box(fluid, system, coupling);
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

// Logs the estimated size of the run file; ConfigError beyond simulate.max_output_size.
void check_output_size(double bytes, const SimulateOptions& o, const std::string& what) {
  const double gb = bytes / 1e9;
  log::info("output: about ", format_bytes(bytes), " (", what, ")");
  if (gb > o.max_output_size)
    throw ConfigError(cat("simulate.max_output_size: the run file would be about ", format_bytes(bytes), " (", what,
                          "), more than the limit of ", o.max_output_size,
                          " GB; write fewer frames (simulate.output_interval", o.kind == RunKind::kWet
                              ? ", coupling.fluid_output_interval"
                              : "",
                          ") or raise simulate.max_output_size"));
}

std::string frames_of(const RunTime& t, double interval) {
  return cat(coupling::output_frames(t.end_time, interval), " frames");
}

void run_wet(dem::System& system, const SimulateOptions& o, io::Context& ctx, const dem::RunMetadata& meta) {
  coupling::WetRunSettings s;
  s.time = o.time;
  s.dem = o.dem;
  s.fluid = o.fluid;
  s.coupling = o.coupling;
  complete_grid(s.fluid, system, s.coupling, o.assembly);
  coupling::WetCheckpoints checkpoints;
  checkpoints.path = fs::path(ctx.output()).replace_extension(".checkpoint.h5").string();
  checkpoints.config_text = ctx.config().resolved_yaml(false);
  checkpoints.restart = ctx.args().get("restart");
  // Under mpirun with several ranks: the grains in blocks, the fluid in z-slabs (coupled_run.hpp).
  std::optional<dem::Domain> domain = make_domain(system, o, ctx);
  coupling::CoupledRun run(system, s, domain ? &*domain : nullptr);
  const std::size_t cells = run.coupling().fluid_options().grid.cell_count();
  check_output_size(coupling::run_output_bytes(system.grains.size(), cells, o.time.end_time, o.time.output_interval,
                                               run.fluid_output_interval()),
                    o,
                    cat(system.grains.size(), " grains in ", frames_of(o.time, o.time.output_interval), "; ", cells,
                        " fluid cells in ", frames_of(o.time, run.fluid_output_interval()), " every ",
                        run.fluid_output_interval(), " s"));
  const coupling::WetRunSummary sum =
      run.run(ctx.output(), ctx.file_info(schema::kRun.name, schema::kRun.version), meta, checkpoints);
  log::info("wrote ", ctx.output(), " (+ .xdmf): ", sum.dem.frames, " grain frames, ", sum.fluid_frames, " fluid frames; ",
            sum.fluid_steps, " fluid steps (", sum.mean_substeps, " DEM steps each) in ", format_duration(sum.dem.wall_seconds),
            " (coverage ", format_duration(sum.seconds_coverage), ", fluid ", format_duration(sum.seconds_fluid),
            "); deepest overlap ", sum.dem.max_overlap, " m");
}

void run_dry(dem::System& system, const SimulateOptions& o, io::Context& ctx, const dem::RunMetadata& meta) {
  const std::string output = ctx.output();
  const std::string checkpoint = fs::path(output).replace_extension(".checkpoint.h5").string();
  const std::string config_text = ctx.config().resolved_yaml(false);
  dem::Runner runner(system, o.time, o.dem);
  size_t nodes = 0;
  for (const auto& g : system.grains) nodes += system.shapes[g.shape].nodes.size();
  log::info("dry iDEM: ", system.grains.size(), " grains (", system.shapes.size(), " shapes, ", nodes, " nodes), ",
            system.walls.size(), " walls; time step ", runner.time_step(), " s (critical ", runner.critical_step(),
            " s), ", o.time.end_time, " s simulated");
  check_output_size(coupling::run_output_bytes(system.grains.size(), 0, o.time.end_time, o.time.output_interval,
                                               o.time.output_interval),
                    o,
                    cat(system.grains.size(), " grains in ", frames_of(o.time, o.time.output_interval)));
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
  runner.write(output, ctx.file_info(schema::kRun.name, schema::kRun.version), meta);
  std::error_code ec;
  if (o.dem.checkpoint_interval > 0) fs::remove(checkpoint, ec);
  log::info("wrote ", output, ": ", sum.frames, " frames, ", sum.steps, " steps in ", format_duration(sum.wall_seconds),
            " (", format_count(sum.steps * static_cast<double>(system.grains.size()) / std::max(sum.wall_seconds, 1e-9)),
            " grain-steps/s); deepest overlap ", sum.max_overlap, " m");
}

// The scene.material keys given for an assembly run replace the assembly's values.
void apply_material_overrides(dem::System& system, const SimulateOptions& o, dem::RunMetadata& meta) {
  if (o.material_overrides.empty()) return;
  const dem::Material given = o.scene.material;
  dem::Material& m = system.material;
  auto has = [&](const char* key) {
    return std::find(o.material_overrides.begin(), o.material_overrides.end(), key) != o.material_overrides.end();
  };
  auto set = [&](const char* key, double& member, double value, const std::string& how) {
    meta.overrides.push_back(cat("scene.material.", key, ": ", value, how, " (assembly: ", member, ")"));
    log::info("override: ", meta.overrides.back());
    member = value;
  };
  if (has("density")) set("density", m.density, given.density, "");
  if (has("friction")) set("friction", m.friction, given.friction, "");
  if (has("normal_stiffness")) set("normal_stiffness", m.normal_stiffness, given.normal_stiffness, "");
  if (has("global_damping")) set("global_damping", m.global_damping, given.global_damping, "");
  if (has("rotational_damping")) {
    double effective = m.rotation_damping();
    set("rotational_damping", effective, given.rotational_damping, "");
    m.rotational_damping = effective;
  }
  if (has("contact_law")) {
    meta.overrides.push_back(cat("scene.material.contact_law: ", dem::contact_laws().name(given.law), " (assembly: ",
                                 dem::contact_laws().name(m.law), ")"));
    log::info("override: ", meta.overrides.back());
    m.law = given.law;
  }
  if (has("shear_stiffness")) {
    set("shear_stiffness", m.shear_stiffness, given.shear_stiffness, "");
  } else if (has("normal_stiffness") || has("poisson_ratio")) {
    set("shear_stiffness", m.shear_stiffness, m.normal_stiffness / (2 * (1 + o.scene.poisson_ratio)),
        cat(" from k_n / (2(1 + ", o.scene.poisson_ratio, "))"));
  }
  if (m.law == dem::ContactLaw::kTraction) {
    // The node areas are the assembly's (its /shapes/nodes/area); the stiffnesses per area not
    // given follow from its k_n at the default node spacing, as for a scene.
    m.normal_stiffness_per_area = given.normal_stiffness_per_area;
    m.shear_stiffness_per_area = given.shear_stiffness_per_area;
    dem::complete_traction(m, system.shapes, o.scene.default_node_spacing, o.scene.poisson_ratio);
    log::info("traction law: ", m.normal_stiffness_per_area, " N/m^3 normal, ", m.shear_stiffness_per_area,
              " N/m^3 shear, per unit node area", o.scene.traction_given ? "" : " (from k_n at the default node spacing)");
  }
  if (has("density")) {
    std::vector<Eigen::Vector3d> omega;
    for (const dem::Grain& g : system.grains) omega.push_back(g.angular_velocity);
    system.assign_mass_properties();
    for (std::size_t i = 0; i < system.grains.size(); ++i) system.grains[i].set_angular_velocity(omega[i]);
  }
}

}  // namespace

void run_simulate(const SimulateOptions& o, io::Context& ctx) {
  const std::string& in = ctx.inputs()[0];
  if (o.kind == RunKind::kAny) throw std::logic_error("simulate: the options were read without the input");
  dem::RunMetadata meta;
  meta.source = in;
  if (o.assembly) {
    const io::Assembly assembly = io::read_assembly(in);
    const auto& g = o.scene.gravity;
    dem::System system = dem::system_from_assembly(assembly, Eigen::Vector3d(g[0], g[1], g[2]));
    apply_material_overrides(system, o, meta);
    for (const std::string& line : o.scene.apply_wall_settings(system)) {
      meta.overrides.push_back(line);
      log::info("override: ", line);
    }
    log::info("assembly M", assembly.morphology, ": mean sphericity ", assembly.mean_sphericity, ", friction ",
              system.material.friction);
    meta.morphology = assembly.morphology;
    meta.mean_sphericity = assembly.mean_sphericity;
    meta.mean_sphericity_wadell = assembly.mean_sphericity_wadell;
    meta.mean_roundness = assembly.mean_roundness;
    if (o.kind == RunKind::kWet) run_wet(system, o, ctx, meta);
    else run_dry(system, o, ctx, meta);
    return;
  }
  if (o.kind == RunKind::kFluid) {
    if (!ctx.args().get("restart").empty())
      throw UsageError("--restart: a fluid run (no grains) keeps no checkpoints to restart from");
    const std::size_t cells = o.fluid.grid.cell_count();
    check_output_size(coupling::run_output_bytes(0, cells, o.time.end_time, o.time.output_interval, o.time.output_interval), o,
                      cat(cells, " fluid cells in ", frames_of(o.time, o.time.output_interval)));
    // Under several ranks the fluid splits into z-slabs (cfd/solver.hpp).
    cfd::run_fluid(o.fluid, o.time, ctx.output(), ctx.file_info(schema::kRun.name, schema::kRun.version),
                   ctx.mpi().size() > 1 ? cfd::FluidDistribution::kSlabs : cfd::FluidDistribution::kSerial);
    return;
  }
  if (!o.scene.has_grains())
    throw ConfigError(cat(in, ": the scene has neither grains (scene.grains) nor a fluid (scene.fluid): nothing to simulate"));
  dem::System system = o.scene.build();
  if (o.kind == RunKind::kWet) run_wet(system, o, ctx, meta);
  else run_dry(system, o, ctx, meta);
}

}  // namespace idem::simulate
