// The collapse sweep over MPI ranks; the header says what runs where and why.
#include "idem/sweep/sweep.hpp"

#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <type_traits>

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
}

void SweepOptions::check() const { options().check(*this, "sweep"); }

std::vector<Task> plan(const SweepOptions& options, const std::string& out_dir) {
  std::vector<int> members = options.morphologies;
  if (members.empty()) {
    members.resize(20);
    std::iota(members.begin(), members.end(), 1);
  }
  std::sort(members.begin(), members.end());
  std::vector<Task> tasks;
  for (const std::string& condition : condition_names().names()) {
    if (std::find(options.conditions.begin(), options.conditions.end(), condition) == options.conditions.end()) continue;
    for (int m : members) {
      Task t;
      char id[16];
      std::snprintf(id, sizeof id, "M%02d", m);
      t.id = id;
      t.condition = condition;
      t.input = (fs::path(options.assemblies) / (t.id + ".h5")).string();
      t.output = (fs::path(out_dir) / "runs" / (t.id + "_" + condition + ".h5")).string();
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
template <class Options, class Work>
void run_in_process(const io::ToolSpec& spec, const std::vector<std::string>& files, const std::vector<std::string>& sets,
                    const std::vector<std::string>& inputs, const std::string& output, Work work,
                    const std::vector<std::string>& extra_args = {}) {
  config::Document doc;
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

// Runs one task in this process; returns its exit code (0: done) and logs the outcome.
int run_task(const Task& task, const SweepOptions& options, const std::vector<std::string>& files,
             const std::vector<std::string>& sets, int rank) {
  const std::string label = cat(task.id, " ", task.condition);
  Timer timer;
  try {
    if (!fs::exists(task.input))
      throw IoError(cat("sweep: ", label, ": the assembly ", task.input, " does not exist (run assemble-column first)"));
    fs::create_directories(fs::path(task.output).parent_path());
    std::vector<std::string> run_files = files;
    if (task.condition == "wet") {
      if (options.wet_config.empty())
        throw ConfigError("sweep: wet runs need sweep.wet_config (--wet-config FILE: the water and the coupling)");
      run_files.push_back(options.wet_config);
    }
    std::vector<std::string> run_sets = sets;
    run_sets.push_back("simulate.end_time=" + config::format_number(options.end_time));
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
    io::ToolSpec simulate_spec = spec_named("simulate", {"scene", "simulate", "coupling"});
    simulate_spec.flags = {{"restart", 0, "CHECKPOINT", "continue from a checkpoint"}};
    run_in_process<simulate::SimulateOptions>(simulate_spec, run_files, run_sets, {task.input}, task.output,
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
  const std::vector<std::vector<std::size_t>> mine = assign(tasks, ranks);
  const std::vector<std::string> files = ctx.args().all("config");
  // --set assignments of the sweep itself stay with it; analyze's go to analyze, the others to
  // every run (as the pipeline passes them to simulate).
  std::vector<std::string> sets, analyze_sets;
  for (const std::string& s : ctx.args().all("set")) {
    if (s.rfind("sweep.", 0) == 0) continue;
    (s.rfind("analyze.", 0) == 0 ? analyze_sets : sets).push_back(s);
  }
  if (rank == 0)
    log::info(cat(tasks.size(), " runs (", join(options.conditions), ", ", options.end_time, " s each) over ",
                  ranks, " rank", ranks == 1 ? "" : "s", " into ", out_dir));
  // Run progress lines would interleave between ranks: each rank reports its runs in one line.
  const log::Level level = log::level();
  if (ranks > 1 && level == log::Level::kNormal) log::set_level(log::Level::kQuiet);
  int worst = 0, skipped = 0, done = 0;
  for (std::size_t t : mine[rank]) {
    const Task& task = tasks[t];
    if (!options.force && fs::exists(task.output)) {
      std::fprintf(stderr, "sweep[%d]: %s %s: %s exists, kept (--force reruns it)\n", rank, task.id.c_str(),
                   task.condition.c_str(), task.output.c_str());
      ++skipped;
      continue;
    }
    std::fprintf(stderr, "sweep[%d]: %s %s: started\n", rank, task.id.c_str(), task.condition.c_str());
    const int code = run_task(task, options, files, sets, rank);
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
  const std::string results = (fs::path(out_dir) / "results").string();
  run_in_process<analysis::AnalyzeOptions>(spec_named("analyze", {"analyze"}), files, analyze_sets, runs, results,
                                           analysis::run_analyze);
  log::info(cat("analyze over ", runs.size(), " runs -> ", results));
}

}  // namespace idem::sweep
