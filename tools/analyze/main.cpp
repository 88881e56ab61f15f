// analyze: runs/*.h5 -> results/*.csv and *.png (runout, fits, energies, plots) and ParaView series.
#include "idem/analysis/analyze.hpp"
#include "idem/io/tool.hpp"

int main(int argc, char** argv) {
  idem::io::ToolSpec spec;
  spec.name = "analyze";
  spec.summary = "measure runout, displacements and energies of collapse runs, fit x_disp = b exp(a S), plot";
  spec.usage = "analyze [options] RUN.h5... -o RESULTS_FOLDER";
  spec.description =
      "Lengths are in mean diameters d, time in sqrt(d/g), energies in m g d (paper section 3). Per run, from\n"
      "the first and the last frame: x_disp = mean(x - x0)/d (spread towards +x), z_disp = mean(z0 - z)/d\n"
      "(the drop, > 0 for a collapse), runout = (front of the connected deposit - initial edge)/d, a grain\n"
      "spanning x +- d_i/2 (its equivalent sphere). The edge is the column's initial front; the deposit is\n"
      "grown from the column's footprint in order of the grains' backs while the free gap along x is at most\n"
      "analyze.deposit_gap d, so a grain bouncing ahead of the pile does not count. Per condition,\n"
      "x_disp = beta exp(alpha S) is fitted by nonlinear least squares on x_disp (Levenberg-Marquardt from\n"
      "the log-linear fit); r2 is on x_disp.\n"
      "Writes runout.csv, fit.csv, energy.csv, PNG figures (trajectories, velocity snapshots, kinetic\n"
      "energy, displacement and maximum energy against sphericity) and, per run, RUN.xdmf + RUN.paraview.h5\n"
      "(the frames as points with velocity, speed and initial height) that ParaView opens.";
  spec.inputs_help = "one or more H5MD runs made by simulate (schema idem/run)";
  spec.sections = {"analyze"};
  spec.min_inputs = 1;
  spec.examples = {"analyze out/runs/*.h5 -o out/results",
                   "analyze runs/M01_dry.h5 runs/M20_dry.h5 --set analyze.snapshot_times=[0,0.05,0.1] -o results",
                   "analyze runs/*_dry.h5 runs/*_wet.h5 --set analyze.deposit_gap=1 --set analyze.paraview=false -o results"};
  idem::analysis::AnalyzeOptions options;
  return idem::io::run_tool(
      spec, argc, argv, [&](idem::config::Section& root) { options.read(root); },
      [&](idem::io::Context& ctx) { idem::analysis::run_analyze(options, ctx); });
}
