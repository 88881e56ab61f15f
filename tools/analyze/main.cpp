// analyze: runs/*.h5 -> results/*.csv and *.png (runout, fits, energies, plots).
#include "idem/core/error.hpp"
#include "idem/io/tool.hpp"

namespace {
struct AnalyzeOptions {
  double rest_speed = 1.0e-3;  // m/s, speed below which a grain counts as deposited
  void read(idem::config::Section& root) {
    auto s = root.section("analyze", "runout, displacement fits, energies and plots");
    s.read("rest_speed", rest_speed, {"m/s", idem::config::Range::positive(), "deposit speed threshold"});
  }
};
}  // namespace

int main(int argc, char** argv) {
  idem::io::ToolSpec spec;
  spec.name = "analyze";
  spec.summary = "measure runout, displacements and energies of collapse runs, fit x_disp = b exp(a S), plot";
  spec.usage = "analyze [options] RUN.h5... -o RESULTS_FOLDER";
  spec.inputs_help = "one or more H5MD runs made by simulate";
  spec.sections = {"analyze"};
  spec.min_inputs = 1;
  spec.examples = {"analyze out/runs/*.h5 -o out/results",
                   "analyze runs/M01_dry.h5 runs/M20_dry.h5 -o results"};
  AnalyzeOptions options;
  return idem::io::run_tool(
      spec, argc, argv, [&](idem::config::Section& root) { options.read(root); },
      [&](idem::io::Context&) {
        throw idem::NotBuiltError("the analysis stage is not built yet (issue #5); nothing was written");
      });
}
