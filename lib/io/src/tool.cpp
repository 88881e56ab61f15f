#include "idem/io/tool.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <new>

#include "idem/core/error.hpp"
#include "idem/core/interrupt.hpp"
#include "idem/core/log.hpp"
#include "idem/core/parallel.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/version.hpp"

namespace idem::io {

const std::vector<std::string>& all_config_sections() {
  static const std::vector<std::string> kSections = {
      "synth_ct", "segment", "edt_build", "assemble", "scene", "simulate", "coupling", "analyze", "sweep"};
  return kSections;
}

std::vector<cli::Flag> common_flags() {
  return {
      {"help", 'h', "", "show this help and exit"},
      {"version", 0, "", "show the version and exit"},
      {"config", 'c', "FILE", "read settings from a YAML file (repeatable; later files win)", true},
      {"set", 0, "KEY=VALUE", "override one setting, e.g. --set simulate.end_time=0.1 (repeatable)", true},
      {"print-config", 0, "", "print the resolved settings (defaults included, with units) and exit"},
      {"output", 'o', "PATH", "where to write the result"},
      {"threads", 0, "N", "worker threads (default: IDEM_THREADS or all cores)"},
      {"quiet", 'q', "", "print nothing but errors (no progress)"},
      {"verbose", 'v', "", "print details"},
  };
}

Context::Context(const ToolSpec& spec, config::Document& config, cli::Parsed args, mpi::Environment& mpi)
    : spec_(spec), config_(config), args_(std::move(args)), mpi_(mpi) {}

std::string Context::creator() const {
  return cat(spec_.name, " ", kVersion, " (idem, git ", kGitRevision, ")");
}

h5::FileInfo Context::file_info(const std::string& schema, const std::string& version) const {
  h5::FileInfo info;
  info.schema = schema;
  info.schema_version = version;
  info.creator = creator();
  info.config = config_.resolved_yaml();
  info.inputs = join(inputs(), "\n");
  return info;
}

namespace {

std::string help_text(const ToolSpec& spec, const std::vector<cli::Flag>& flags) {
  std::string h = cat(spec.name, ": ", spec.summary, "\n\nUsage: ", spec.usage, "\n");
  if (!spec.description.empty()) h += "\n" + spec.description + "\n";
  if (!spec.inputs_help.empty()) h += "\nInputs: " + spec.inputs_help + "\n";
  h += "\nOptions:\n" + cli::format_flags(flags);
  if (!spec.sections.empty())
    h += cat("\nConfiguration sections: ", join(spec.sections),
             ". Every key, its default, unit and allowed range: ", spec.name, " --print-config\n");
  h += "\nExit codes: 0 success; 1 usage or configuration error; 2 input/output or file-schema\n"
       "error; 3 numerical failure; 130 interrupted.\n";
  if (!spec.examples.empty()) {
    h += "\nExamples:\n";
    for (const auto& e : spec.examples) h += "  " + e + "\n";
  }
  return h;
}

int thread_setting(const cli::Parsed& args) {
  std::string t = args.get("threads");
  if (t.empty()) {
    const char* env = std::getenv("IDEM_THREADS");
    if (!env) return 0;
    t = env;
  }
  char* end = nullptr;
  const long n = std::strtol(t.c_str(), &end, 10);
  if (t.empty() || *end || n < 0 || n > 4096)
    throw UsageError(cat("--threads: expected a whole number in [0, 4096] (0: all cores), got '", t, "'"));
  return static_cast<int>(n);
}

}  // namespace

int run_tool(const ToolSpec& spec, int argc, char** argv, const ReadOptions& read_options,
             const RunTool& run) {
  return run_tool(
      spec, argc, argv,
      ReadOptionsForInputs([&](config::Section& root, const std::vector<std::string>&) { read_options(root); }), run);
}

int run_tool(const ToolSpec& spec, int argc, char** argv, const ReadOptionsForInputs& read_options,
             const RunTool& run) {
  log::set_tool_name(spec.name);
  std::vector<cli::Flag> flags = common_flags();
  flags.insert(flags.end(), spec.flags.begin(), spec.flags.end());
  try {
    mpi::Environment mpi;
    log::set_rank(mpi.rank(), mpi.size());
    try {
      const std::vector<std::string> args(argv + 1, argv + argc);
      cli::Parsed parsed = cli::parse(flags, args);
      if (parsed.has("help")) {
        if (log::is_root()) std::cout << help_text(spec, flags);
        return 0;
      }
      if (parsed.has("version")) {
        if (log::is_root()) std::cout << spec.name << " (idem) " << kVersion << " (git " << kGitRevision << ")\n";
        return 0;
      }
      if (parsed.has("quiet")) log::set_level(log::Level::kQuiet);
      if (parsed.has("verbose")) log::set_level(log::Level::kVerbose);
      set_thread_count(thread_setting(parsed));

      config::Document doc;
      if (spec.yaml_inputs_are_config)
        for (const auto& in : parsed.positional())
          if (ends_with(in, ".yaml") || ends_with(in, ".yml")) doc.merge_file(in);
      for (const auto& file : parsed.all("config")) doc.merge_file(file);
      for (const auto& [flag, value] : parsed.ordered()) {
        if (flag == "set") {
          doc.apply_set(value);
          continue;
        }
        for (const auto& f : spec.flags)
          if (f.name == flag && !f.config_key.empty())
            doc.apply_set(f.config_key + "=" + value, cat("--", flag, " ", value));
      }
      std::vector<std::string> foreign;
      for (const auto& s : all_config_sections())
        if (std::find(spec.sections.begin(), spec.sections.end(), s) == spec.sections.end()) foreign.push_back(s);
      doc.allow_foreign_sections(foreign);
      config::Section root = doc.root();
      read_options(root, parsed.positional());
      doc.check_unused();

      if (parsed.has("print-config")) {
        if (log::is_root()) std::cout << doc.resolved_yaml();
        return 0;
      }
      const int n = static_cast<int>(parsed.positional().size());
      if (n < spec.min_inputs || (spec.max_inputs >= 0 && n > spec.max_inputs)) {
        std::string want = spec.min_inputs == spec.max_inputs
                               ? cat(spec.min_inputs)
                               : (spec.max_inputs < 0 ? cat("at least ", spec.min_inputs)
                                                      : cat(spec.min_inputs, " to ", spec.max_inputs));
        throw UsageError(cat("expected ", want, " input", spec.max_inputs == 1 ? "" : "s",
                             spec.inputs_help.empty() ? "" : " (" + spec.inputs_help + ")", ", got ", n,
                             n ? cat(": ", join(parsed.positional(), " ")) : std::string(),
                             "; usage: ", spec.usage));
      }
      if (spec.output_required && parsed.get("output").empty())
        throw UsageError(cat("no output given: use -o PATH; usage: ", spec.usage));

      install_interrupt_handlers();
      Context ctx(spec, doc, std::move(parsed), mpi);
      run(ctx);
      check_interrupt();
      return 0;
    } catch (const Interrupted&) {
      log::clear_progress_line();
      log::error("interrupted; finished outputs are kept, the one in progress was removed");
      return static_cast<int>(ExitCode::kInterrupted);
    } catch (const Error& e) {
      log::clear_progress_line();
      log::error(e.what());
      return static_cast<int>(e.code());
    } catch (const std::bad_alloc&) {
      log::clear_progress_line();
      log::error("out of memory (see the memory estimate above; reduce the problem or use a larger machine)");
      return static_cast<int>(ExitCode::kInput);
    } catch (const std::exception& e) {
      log::clear_progress_line();
      log::error("internal error: ", e.what());
      return static_cast<int>(ExitCode::kNumerical);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: cannot start: %s\n", spec.name.c_str(), e.what());
    return 1;
  }
}

}  // namespace idem::io
