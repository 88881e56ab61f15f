// sweep: the M01-M20 dry and wet collapses over MPI ranks, each rank taking whole runs, then analyze.
#include "idem/io/tool.hpp"
#include "idem/sweep/sweep.hpp"

int main(int argc, char** argv) {
  idem::io::ToolSpec spec;
  spec.name = "sweep";
  spec.summary = "run the collapse sweep (dry and wet runs of M01-M20) over MPI ranks, then analyze";
  spec.usage = "sweep [options] --assemblies DIR -o OUT   (under mpirun -n N for N ranks)";
  spec.description =
      "Runs simulate on ASSEMBLIES/Mxx.h5 for every member and condition asked for, writing\n"
      "OUT/runs/Mxx_dry.h5 and OUT/runs/Mxx_wet.h5 (wet: the -c files, then --wet-config), and then\n"
      "analyze over all of them into OUT/results: the files of `make -C pipelines dry-sweep` or\n"
      "`wet-sweep`, bit for bit at the same --threads. Each MPI rank takes whole runs, assigned longest\n"
      "first before any starts; hosts come from mpirun (--hostfile). Runs whose output exists are\n"
      "kept (a stopped sweep resumes); --force reruns them. A failed run does not stop the others.\n"
      "--grid KEY=[V1,V2,...] (repeatable, or the map sweep.grid) crosses any run settings with the\n"
      "members and conditions: each combination's runs get --set KEY=V and go to OUT/KEY=V/.../runs/,\n"
      "and analyze takes them all into OUT/results with a column per KEY (analyze.keys) and a fit per\n"
      "condition and combination. Every combination is checked before any run starts.";
  spec.sections = {"sweep"};
  spec.output_required = true;
  spec.min_inputs = spec.max_inputs = 0;
  spec.flags = {
      {"assemblies", 0, "DIR", "folder of the Mxx.h5 assemblies", false, "sweep.assemblies"},
      {"morphologies", 0, "LIST", "members, e.g. [1,10,20] (default: 1-20)", false, "sweep.morphologies"},
      {"conditions", 0, "LIST", "[dry], [wet] or [dry,wet] (default)", false, "sweep.conditions"},
      {"end-time", 0, "S", "simulated seconds per run (default 0.45)", false, "sweep.end_time"},
      {"wet-config", 0, "FILE", "the wet runs' extra configuration (configs/wet.yaml)", false, "sweep.wet_config"},
      {"grid", 0, "KEY=[V1,V2,...]",
       "cross a setting's values with the members and conditions (repeatable; every combination, each in "
       "OUT/KEY=V/.../runs; the tables get a column per KEY)",
       true, ""},
      {"force", 0, "", "rerun runs whose output exists", false, ""},
  };
  spec.examples = {
      "mpirun -n 2 sweep -c configs/project.yaml --assemblies out/assemblies --wet-config configs/wet.yaml -o out",
      "mpirun --hostfile hosts -n 16 sweep -c configs/project.yaml --assemblies out/assemblies "
      "--wet-config configs/wet.yaml --threads 4 -o out",
      "sweep -c configs/project.yaml --assemblies out/assemblies --conditions [dry] --morphologies [1,20] -o out",
      "sweep -c configs/project.yaml --assemblies out/assemblies --conditions [dry] --morphologies [1,10,20] "
      "--grid scene.material.global_damping=[0,5,10,20] --grid simulate.safety=[0.25,0.5] -o out/damping"};
  idem::sweep::SweepOptions options;
  return idem::io::run_tool(
      spec, argc, argv, [&](idem::config::Section& root) { options.read(root); },
      [&](idem::io::Context& ctx) {
        if (ctx.args().has("force")) options.force = true;
        for (const std::string& g : ctx.args().all("grid")) options.add_grid(g, "--grid " + g);
        idem::sweep::run_sweep(options, ctx);
      });
}
