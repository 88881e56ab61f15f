// check-files: idem's HDF5 files against their contracts (docs/file-formats.md).
// The work is io::run_check_files (lib/io/include/idem/io/contracts.hpp).
#include "idem/io/contracts.hpp"
#include "idem/io/tool.hpp"

int main(int argc, char** argv) {
  idem::io::ToolSpec spec;
  spec.name = "check-files";
  spec.summary = "check idem's HDF5 files against their contracts (datasets, shapes, units, attributes)";
  spec.usage = "check-files [options] FILE.h5...";
  spec.description =
      "Reads each file's root 'schema' attribute and checks the file against that schema's contract\n"
      "(docs/file-formats.md): idem/labels, idem/grains (with its .vdb), idem/assembly (with its .vdb),\n"
      "idem/run (H5MD 1.1, with the .xdmf of its fluid fields), idem/checkpoint and idem/paraview-frames\n"
      "(with its .xdmf). It checks the root attributes, every dataset the contract names (present,\n"
      "integers, reals or text, rank, widths, row counts that agree, the 'unit' attribute), the\n"
      "attributes readers need, cross-references (node offsets, shape indices, one level-set grid per\n"
      "grain with its voxel-unit metadata, the datasets an .xdmf refers to) and cheap invariants of the\n"
      "values (finite, positive volumes and masses, unit quaternions, moments a body can have, sorted\n"
      "semi-axes). It does not judge whether the physics is right. Prints 'FILE: ok (SCHEMA VERSION)'\n"
      "or one line 'FILE: OBJECT: problem' per problem on stdout; exits 2 when any file breaks its\n"
      "contract.";
  spec.inputs_help = "idem HDF5 files: labels.h5, grains.h5, assemblies, runs, checkpoints, RUN.paraview.h5";
  spec.min_inputs = 1;
  spec.output_required = false;
  spec.examples = {"check-files out/labels.h5 out/grains.h5 out/assemblies/M01.h5",
                   "check-files out/runs/*.h5 out/results/*.paraview.h5",
                   "check-files runs/M01_wet.h5     # also checks runs/M01_wet.xdmf"};
  return idem::io::run_tool(
      spec, argc, argv, [](idem::config::Section&) {}, [](idem::io::Context& ctx) { idem::io::run_check_files(ctx); });
}
