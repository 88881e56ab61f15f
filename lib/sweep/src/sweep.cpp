// The collapse sweep over MPI ranks; the header says what runs where and why.
#include "idem/sweep/sweep.hpp"

#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <type_traits>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "idem/analysis/analyze.hpp"
#include "idem/core/cli.hpp"
#include "idem/core/error.hpp"
#include "idem/core/interrupt.hpp"
#include "idem/core/log.hpp"
#include "idem/core/mpi_env.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/timer.hpp"
#include "idem/simulate/simulate.hpp"
#include "idem/io/tool.hpp"

namespace fs = std::filesystem;

namespace idem::sweep {

using config::Range;

namespace {

// The conditions' one name table, in the order the runs are planned.
const config::Choices<std::string>& condition_names() {
  static const config::Choices<std::string> table =
      config::names({{"dry", "the grains alone"}, {"wet", "CFD-iDEM, with wet_config merged last"}});
  return table;
}

}  // namespace

const config::OptionTable<SweepOptions>& SweepOptions::options() {
  using O = SweepOptions;
  static const config::OptionTable<O> table{
      {
          config::path("assemblies", &O::assemblies, {"", {}, "folder of the Mxx.h5 assemblies (assemble-column's output)"}),
          {"morphologies", &O::morphologies, {"", Range::closed(1, 999), "members to run; empty: 1-20"}},
          {"conditions", &O::conditions, {"", {}, cat(join(condition_names().names(), ", "), ", or both")}},
          {"end_time", &O::end_time, {"s", Range::positive(), "simulate.end_time of every run"}},
          config::path("wet_config", &O::wet_config, {"", {}, "configuration merged after the -c files for the wet runs"}),
          {"analyze", &O::analyze, {"", {}, "run analyze over all the runs on rank 0 at the end"}},
          {"force", &O::force, {"", {}, "rerun runs whose output exists (otherwise they are kept)"}},
          {"wet_cost", &O::wet_cost, {"", Range::positive(), "a wet run's cost in dry runs, for the assignment to ranks"}},
          {"checkpoint_interval", &O::checkpoint_interval,
           {"min", Range::non_negative(),
            "wall-clock minutes between each run's checkpoints; a stopped sweep restarts its unfinished runs from them; "
            "0: none"}},
      },
      {
          {"conditions", [](const O& o) -> std::string {
             if (o.conditions.empty()) return "give dry, wet or both";
             for (std::size_t i = 0; i < o.conditions.size(); ++i) {
               if (std::string p = condition_names().problem(o.conditions[i]); !p.empty()) return p;
               for (std::size_t j = 0; j < i; ++j)
                 if (o.conditions[i] == o.conditions[j]) return cat("'", o.conditions[i], "' is given twice");
             }
             return "";
           }},
          {"morphologies", [](const O& o) -> std::string {
             for (std::size_t i = 0; i < o.morphologies.size(); ++i)
               for (std::size_t j = 0; j < i; ++j)
                 if (o.morphologies[i] == o.morphologies[j]) return cat("member ", o.morphologies[i], " is given twice");
             return "";
           }},
      }};
  return table;
}

void SweepOptions::read(config::Section& root) {
  config::Section s = root.section("sweep", "the collapse sweep over MPI ranks (the sweep tool)");
  options().read(s, *this);
  if (!s.has("grid")) return;
  if (!s.is_map("grid")) s.fail("grid", "expected a map of configuration keys to lists of values, e.g. "
                                        "{scene.material.global_damping: [0, 20]}");
  config::Section g = s.section("grid", "settings crossed with the members and conditions (KEY: [V1, V2, ...])");
  for (const std::string& key : g.user_keys()) {
    std::vector<std::string> values;
    if (g.is_scalar(key)) {
      std::string one;
      g.read(key, one);
      values.push_back(one);
    } else {
      g.read(key, values);
    }
    add_grid(cat(key, "=[", join(values, ", "), "]"), g.child_path(key));
  }
}

void SweepOptions::add_grid(const std::string& assignment, const std::string& source) {
  const auto eq = assignment.find('=');
  const std::string key = trim(assignment.substr(0, eq == std::string::npos ? 0 : eq));
  if (eq == std::string::npos || key.empty())
    throw ConfigError(cat(source, ": expected KEY=[V1,V2,...], e.g. scene.material.global_damping=[0,20]"));
  if (key.find('.') == std::string::npos || key.front() == '.' || key.back() == '.' ||
      key.find_first_of(" ,[]=") != std::string::npos)
    throw ConfigError(cat(source, ": '", key, "' is not a configuration key (section.key, e.g. scene.material.friction)"));
  if (key.rfind("sweep.", 0) == 0 || key.rfind("analyze.", 0) == 0)
    throw ConfigError(cat(source, ": ", key, " is a setting of the sweep or of its one analyze, not of the runs; ",
                          "the grid crosses run settings (simulate.*, scene.*, coupling.*)"));
  for (const GridAxis& a : grid)
    if (a.key == key) throw ConfigError(cat(source, ": ", key, " is already in the grid"));
  const std::string text = assignment.substr(eq + 1);
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(cat(source, ": cannot parse the values '", text, "': ", e.msg));
  }
  GridAxis axis;
  axis.key = key;
  if (node.IsScalar()) {
    axis.values.push_back(node.Scalar());
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (!node[i].IsScalar())
        throw ConfigError(cat(source, ": value ", i + 1, " of ", key, " is not a single value (lists and maps are not "
                              "grid values)"));
      axis.values.push_back(node[i].Scalar());
    }
  }
  if (axis.values.empty()) throw ConfigError(cat(source, ": ", key, " has no values"));
  for (std::size_t i = 0; i < axis.values.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (axis.values[i] == axis.values[j])
        throw ConfigError(cat(source, ": ", key, " takes the value ", axis.values[i], " twice"));
  grid.push_back(std::move(axis));
}

std::vector<Combination> combinations(const std::vector<GridAxis>& grid) {
  std::vector<Combination> out(1);
  std::vector<std::string> keys;
  for (const GridAxis& a : grid) keys.push_back(a.key);
  const std::vector<std::string> names = config::short_key_names(keys);
  for (std::size_t k = 0; k < grid.size(); ++k) {
    std::vector<Combination> next;
    for (const Combination& c : out)
      for (const std::string& v : grid[k].values) {
        Combination n = c;
        n.folder += cat(n.folder.empty() ? "" : "/", names[k], "=", config::file_safe(v));
        n.sets.push_back(cat(grid[k].key, "=", v));
        next.push_back(std::move(n));
      }
    out = std::move(next);
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (out[i].folder == out[j].folder)
        throw ConfigError(cat("sweep.grid: two combinations would share the folder ", out[i].folder,
                              " (values that differ only in characters other than letters, digits, . - + _)"));
  return out;
}

void SweepOptions::check() const { options().check(*this, "sweep"); }

std::vector<Task> plan(const SweepOptions& options, const std::string& out_dir) {
  std::vector<int> members = options.morphologies;
  if (members.empty()) {
    members.resize(20);
    std::iota(members.begin(), members.end(), 1);
  }
  std::sort(members.begin(), members.end());
  const std::vector<Combination> combos = combinations(options.grid);
  std::vector<Task> tasks;
  for (std::size_t c = 0; c < combos.size(); ++c)
    for (const std::string& condition : condition_names().names()) {
      if (std::find(options.conditions.begin(), options.conditions.end(), condition) == options.conditions.end())
        continue;
      for (int m : members) {
        Task t;
        char id[16];
        std::snprintf(id, sizeof id, "M%02d", m);
        t.id = id;
        t.condition = condition;
        t.input = (fs::path(options.assemblies) / (t.id + ".h5")).string();
        t.output = (fs::path(out_dir) / combos[c].folder / "runs" / (t.id + "_" + condition + ".h5")).string();
        t.combination = c;
        t.cost = t.condition == "wet" ? options.wet_cost : 1.0;
        tasks.push_back(std::move(t));
      }
    }
  return tasks;
}

std::vector<std::vector<std::size_t>> assign(const std::vector<Task>& tasks, int ranks) {
  if (ranks < 1) throw ConfigError(cat("sweep: the rank count must be at least 1, got ", ranks));
  std::vector<std::size_t> order(tasks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return tasks[a].cost > tasks[b].cost; });
  std::vector<std::vector<std::size_t>> out(ranks);
  std::vector<double> load(ranks, 0.0);
  for (std::size_t t : order) {
    const int r = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
    out[r].push_back(t);
    load[r] += tasks[t].cost;
  }
  return out;
}

namespace {

// The tool specs the runs are made under, so that their files name the tool that made them as
// the serial pipeline's do ("simulate 0.1.0 (git …)").
io::ToolSpec spec_named(const std::string& name, std::vector<std::string> sections) {
  io::ToolSpec spec;
  spec.name = name;
  spec.sections = std::move(sections);
  return spec;
}

// What `spec`'s tool would do with these -c files, --set assignments, inputs and output, done
// in this process as rank 0 of 1: the configuration built, read by Options and checked for
// unused keys as run_tool does (io/tool.hpp), then `work`.
template <class Options>
Options configure(config::Document& doc, const io::ToolSpec& spec, const std::vector<std::string>& files,
                  const std::vector<std::string>& sets, const std::vector<std::string>& inputs) {
  for (const std::string& f : files) doc.merge_file(f);
  for (const std::string& s : sets) doc.apply_set(s);
  std::vector<std::string> foreign;
  for (const std::string& s : io::all_config_sections())
    if (std::find(spec.sections.begin(), spec.sections.end(), s) == spec.sections.end()) foreign.push_back(s);
  doc.allow_foreign_sections(foreign);
  Options options;
  config::Section root = doc.root();
  if constexpr (std::is_invocable_v<decltype(&Options::read), Options&, config::Section&, const std::vector<std::string>&>)
    options.read(root, inputs);
  else
    options.read(root);
  doc.check_unused();
  return options;
}

template <class Options, class Work>
void run_in_process(const io::ToolSpec& spec, const std::vector<std::string>& files, const std::vector<std::string>& sets,
                    const std::vector<std::string>& inputs, const std::string& output, Work work,
                    const std::vector<std::string>& extra_args = {}) {
  config::Document doc;
  const Options options = configure<Options>(doc, spec, files, sets, inputs);
  std::vector<std::string> args = inputs;
  args.push_back("--output");
  args.push_back(output);
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  std::vector<cli::Flag> flags = io::common_flags();
  flags.insert(flags.end(), spec.flags.begin(), spec.flags.end());
  mpi::Environment alone(mpi::Environment::Solo{});
  io::Context ctx(spec, doc, cli::parse(flags, args), alone);
  work(options, ctx);
}

// The -c files and --set assignments of a task's simulate: the sweep's, the wet configuration
// for a wet run, the end time, then the task's combination of the grid.
std::pair<std::vector<std::string>, std::vector<std::string>> run_configuration(
    const Task& task, const SweepOptions& options, const std::vector<Combination>& combos,
    const std::vector<std::string>& files, const std::vector<std::string>& sets) {
  std::vector<std::string> run_files = files;
  if (task.condition == "wet") {
    if (options.wet_config.empty())
      throw ConfigError("sweep: wet runs need sweep.wet_config (--wet-config FILE: the water and the coupling)");
    run_files.push_back(options.wet_config);
  }
  std::vector<std::string> run_sets = sets;
  run_sets.push_back("simulate.end_time=" + config::format_number(options.end_time));
  const Combination& c = combos.at(task.combination);
  run_sets.insert(run_sets.end(), c.sets.begin(), c.sets.end());
  return {run_files, run_sets};
}

io::ToolSpec simulate_spec() {
  io::ToolSpec spec = spec_named("simulate", {"scene", "simulate", "coupling"});
  spec.flags = {{"restart", 0, "CHECKPOINT", "continue from a checkpoint"}};
  return spec;
}

std::string task_label(const Task& task, const std::vector<Combination>& combos) {
  const std::string& folder = combos.at(task.combination).folder;
  return cat(task.id, " ", task.condition, folder.empty() ? std::string() : cat(" [", folder, "]"));
}

// Runs one task in this process; returns its exit code (0: done) and logs the outcome.
int run_task(const Task& task, const SweepOptions& options, const std::vector<Combination>& combos,
             const std::vector<std::string>& files, const std::vector<std::string>& sets, int rank) {
  const std::string label = task_label(task, combos);
  Timer timer;
  try {
    if (!fs::exists(task.input))
      throw IoError(cat("sweep: ", label, ": the assembly ", task.input, " does not exist (run assemble-column first)"));
    fs::create_directories(fs::path(task.output).parent_path());
    auto [run_files, run_sets] = run_configuration(task, options, combos, files, sets);
    // Checkpoints: an unfinished run of an earlier sweep continues from its own (simulate's
    // --restart, which refuses one written with other settings); --force starts afresh.
    std::vector<std::string> extra;
    const std::string checkpoint = fs::path(task.output).replace_extension(".checkpoint.h5").string();
    if (options.checkpoint_interval > 0) {
      run_sets.push_back("simulate.checkpoint_interval=" + config::format_number(options.checkpoint_interval));
      std::error_code ec;
      if (options.force) fs::remove(checkpoint, ec);
      if (fs::exists(checkpoint)) {
        extra = {"--restart", checkpoint};
        std::fprintf(stderr, "sweep[%d]: %s: continuing from %s\n", rank, label.c_str(), checkpoint.c_str());
      }
    }
    run_in_process<simulate::SimulateOptions>(simulate_spec(), run_files, run_sets, {task.input}, task.output,
                                              simulate::run_simulate, extra);
    std::fprintf(stderr, "sweep[%d]: %s: done in %s -> %s\n", rank, label.c_str(), format_duration(timer.seconds()).c_str(),
                 task.output.c_str());
    return 0;
  } catch (const Interrupted&) {
    throw;
  } catch (const Error& e) {
    std::fprintf(stderr, "sweep[%d]: %s: failed after %s: %s\n", rank, label.c_str(),
                 format_duration(timer.seconds()).c_str(), e.what());
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {  // out of memory, an internal error: this run only
    std::fprintf(stderr, "sweep[%d]: %s: failed after %s: %s\n", rank, label.c_str(),
                 format_duration(timer.seconds()).c_str(), e.what());
    return static_cast<int>(ExitCode::kNumerical);
  }
}

}  // namespace

void run_sweep(const SweepOptions& options, io::Context& ctx) {
  options.check();
  const int rank = ctx.mpi().rank(), ranks = ctx.mpi().size();
  const std::string out_dir = ctx.output();
  if (options.assemblies.empty())
    throw ConfigError("sweep: no assemblies folder: give --assemblies DIR (sweep.assemblies)");
  const std::vector<Task> tasks = plan(options, out_dir);
  const std::vector<Combination> combos = combinations(options.grid);
  // The runs already done are kept (unless --force) and left out of the assignment, so that a
  // resumed sweep spreads what is left over every rank. Rank 0 looks and tells the others: a run
  // finishing while a slower rank looked would otherwise give the ranks different plans.
  std::vector<char> kept(tasks.size(), 0);
  if (rank == 0 && !options.force)
    for (std::size_t i = 0; i < tasks.size(); ++i) kept[i] = fs::exists(tasks[i].output) ? 1 : 0;
  if (ctx.mpi().active() && !kept.empty())
    MPI_Bcast(kept.data(), static_cast<int>(kept.size()), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<Task> pending;
  std::vector<std::size_t> pending_index;
  for (std::size_t i = 0; i < tasks.size(); ++i)
    if (!kept[i]) {
      pending.push_back(tasks[i]);
      pending_index.push_back(i);
    }
  std::vector<std::vector<std::size_t>> mine = assign(pending, ranks);
  for (auto& list : mine)
    for (std::size_t& t : list) t = pending_index[t];
  const std::vector<std::string> files = ctx.args().all("config");
  // --set assignments of the sweep itself stay with it; analyze's go to analyze, the others to
  // every run (as the pipeline passes them to simulate).
  std::vector<std::string> sets, analyze_sets;
  for (const std::string& s : ctx.args().all("set")) {
    if (s.rfind("sweep.", 0) == 0) continue;
    (s.rfind("analyze.", 0) == 0 ? analyze_sets : sets).push_back(s);
  }
  // Every combination's configuration, read for each condition as its runs will read it, before
  // any run starts: a misspelt key or a value out of range stops the sweep here.
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const Task& t = tasks[i];
    if (i > 0 && tasks[i - 1].combination == t.combination && tasks[i - 1].condition == t.condition) continue;
    auto [run_files, run_sets] = run_configuration(t, options, combos, files, sets);
    try {
      config::Document doc;
      configure<simulate::SimulateOptions>(doc, simulate_spec(), run_files, run_sets, {t.input});
    } catch (const ConfigError& e) {
      const std::string& folder = combos[t.combination].folder;
      throw ConfigError(cat("sweep: the ", t.condition, " runs", folder.empty() ? std::string() : cat(" of ", folder),
                            " would not start: ", e.what()));
    }
  }
  if (rank == 0) {
    std::vector<std::string> keys;
    for (const GridAxis& a : options.grid) keys.push_back(cat(a.key, " (", a.values.size(), ")"));
    log::info(cat(tasks.size(), " runs (", join(options.conditions), ", ", options.end_time, " s each",
                  keys.empty() ? std::string() : cat("; ", combos.size(), " combinations of ", join(keys, " x ")),
                  ") over ", ranks, " rank", ranks == 1 ? "" : "s", " into ", out_dir));
  }
  // Run progress lines would interleave between ranks: each rank reports its runs in one line.
  const log::Level level = log::level();
  if (ranks > 1 && level == log::Level::kNormal) log::set_level(log::Level::kQuiet);
  int worst = 0, skipped = 0, done = 0;
  if (rank == 0)
    for (std::size_t t = 0; t < tasks.size(); ++t)
      if (kept[t]) {
        std::fprintf(stderr, "sweep[%d]: %s: %s exists, kept (--force reruns it)\n", rank,
                     task_label(tasks[t], combos).c_str(), tasks[t].output.c_str());
        ++skipped;
      }
  for (std::size_t t : mine[rank]) {
    const Task& task = tasks[t];
    std::fprintf(stderr, "sweep[%d]: %s: started\n", rank, task_label(task, combos).c_str());
    const int code = run_task(task, options, combos, files, sets, rank);
    worst = std::max(worst, code);
    if (code == 0) ++done;
    check_interrupt();
  }
  log::set_level(level);
  int counts[3] = {worst, done, skipped}, totals[3] = {0, 0, 0};
  if (ctx.mpi().active()) {
    MPI_Allreduce(&counts[0], &totals[0], 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Allreduce(&counts[1], &totals[1], 2, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  } else {
    std::copy(counts, counts + 3, totals);
  }
  if (totals[0] != 0) {
    const std::string message =
        cat("sweep: some runs failed (their messages above); ", totals[1], " done, ", totals[2], " kept; analyze not run");
    if (totals[0] == static_cast<int>(ExitCode::kNumerical)) throw NumericalError(message);
    if (totals[0] == static_cast<int>(ExitCode::kInput)) throw IoError(message);
    throw ConfigError(message);
  }
  if (rank == 0) log::info(cat(totals[1], " runs done, ", totals[2], " kept"));
  if (!options.analyze || rank != 0) return;
  std::vector<std::string> runs;
  for (const Task& t : tasks) runs.push_back(t.output);
  if (!options.grid.empty()) {
    std::vector<std::string> keys;
    for (const GridAxis& a : options.grid) keys.push_back(a.key);
    analyze_sets.push_back(cat("analyze.keys=[", join(keys, ", "), "]"));
  }
  const std::string results = (fs::path(out_dir) / "results").string();
  run_in_process<analysis::AnalyzeOptions>(spec_named("analyze", {"analyze"}), files, analyze_sets, runs, results,
                                           analysis::run_analyze);
  log::info(cat("analyze over ", runs.size(), " runs -> ", results));
}

}  // namespace idem::sweep
