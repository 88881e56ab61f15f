// The common command-line contract of idem's tools (docs/command-line.md), in one place.
// A tool's main() declares a ToolSpec (name, usage, its own flags, examples), a function that
// reads its options from the configuration, and a function that does the work; run_tool()
// does the rest: --help and --version, -c/--set/--print-config, -o, -q/-v, --threads, the MPI
// environment, interrupt handling, and the mapping of typed errors to exit codes, printed as
// "tool: message".
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "idem/core/cli.hpp"
#include "idem/core/mpi_env.hpp"
#include "idem/io/config.hpp"
#include "idem/io/h5.hpp"

namespace idem::io {

struct ToolSpec {
  std::string name;         // "segment"
  std::string summary;      // one line: what it makes from what
  std::string usage;        // "segment [options] SLICES -o labels.h5"
  std::string description;  // a paragraph or two
  std::vector<cli::Flag> flags;          // the tool's own flags, besides the common ones
  std::vector<std::string> sections;     // configuration sections this tool reads
  std::vector<std::string> examples;     // sample runs, shown last in --help
  int min_inputs = 0;
  int max_inputs = -1;                   // -1: any number
  std::string inputs_help;               // "a folder of slices, a multi-page TIFF or an HDF5 volume"
  bool output_required = true;
  // Inputs ending in .yaml or .yml are merged into the configuration before any -c file
  // (simulate's YAML scenes), and are then checked key by key like any config file.
  bool yaml_inputs_are_config = false;
};

class Context {
 public:
  Context(const ToolSpec& spec, config::Document& config, cli::Parsed args, mpi::Environment& mpi);
  const ToolSpec& spec() const { return spec_; }
  config::Document& config() { return config_; }
  const cli::Parsed& args() const { return args_; }
  const std::vector<std::string>& inputs() const { return args_.positional(); }
  std::string output() const { return args_.get("output"); }
  mpi::Environment& mpi() { return mpi_; }
  // "segment 0.1.0 (git 1a2b3c)"
  std::string creator() const;
  // Root attributes for an output file, with this run's resolved config and inputs.
  h5::FileInfo file_info(const std::string& schema, const std::string& version) const;

 private:
  const ToolSpec& spec_;
  config::Document& config_;
  cli::Parsed args_;
  mpi::Environment& mpi_;
};

using ReadOptions = std::function<void(config::Section& root)>;
// The same for a tool whose settings depend on its inputs (simulate reads only the sections a run
// of its input's kind uses): the positional inputs, as given, before they are checked.
using ReadOptionsForInputs = std::function<void(config::Section& root, const std::vector<std::string>& inputs)>;
using RunTool = std::function<void(Context&)>;

// Parses, configures and runs a tool; returns the process exit code.
int run_tool(const ToolSpec& spec, int argc, char** argv, const ReadOptions& read_options,
             const RunTool& run);
int run_tool(const ToolSpec& spec, int argc, char** argv, const ReadOptionsForInputs& read_options,
             const RunTool& run);

// The top-level configuration sections of all idem tools, so that one project config can hold
// them all: each tool checks its own sections and accepts the others' names.
const std::vector<std::string>& all_config_sections();

// The common flags every tool takes.
std::vector<cli::Flag> common_flags();

}  // namespace idem::io
