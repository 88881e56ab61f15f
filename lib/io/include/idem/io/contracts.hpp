// Checking idem's HDF5 files against their contracts, as docs/file-formats.md states them: what
// each file must hold for the tools that read it, and what its documentation promises.
//
// check_file() opens a file, reads its root `schema` attribute and checks the file against the
// contract of that schema:
//   idem/labels           labels.h5 (segment) and truth.h5 (synth-ct)
//   idem/grains           grains.h5 (edt-build), with grains.vdb beside it
//   idem/assembly         assemblies/Mxx.h5 (assemble-column), with Mxx.vdb beside it
//   idem/run              a run of simulate (H5MD 1.1; dry, wet or fluid alone), with the .xdmf
//                         beside it when it holds fluid fields
//   idem/checkpoint       a checkpoint of simulate (RUN.checkpoint.h5)
//   idem/paraview-frames  analyze's RUN.paraview.h5, with RUN.xdmf beside it
// What is checked, for every contract:
//   - the root attributes every idem file carries (schema, schema_version with the major
//     version this build reads, creator, config, inputs), as text;
//   - every dataset and group the contract names: present, a dataset (or a group), integers,
//     reals or text as documented, its rank and trailing widths, row counts that agree with one
//     another ([n] per grain, [F] per frame, [n+1] offsets), and its `unit` attribute equal to
//     the documented unit;
//   - the attributes the readers need (voxel_size, /parameters' condition, the fields' origin
//     and spacing, …);
//   - cross-references: node offsets against node rows, shape indices against the shapes, ids
//     that are unique, label counts against the labelled volume, the level-set grid of every
//     grain in the .vdb beside the file (float level sets in voxel units with idem_spacing,
//     idem_origin and idem_dense_dims metadata, the spacing equal to /grains/level_set_spacing),
//     every HDF dataset an .xdmf refers to (present, with the dimensions it states) and its frame
//     count;
//   - cheap invariants of the values: finite numbers, positive volumes, masses and spacings, unit
//     quaternions and normals, principal moments that a body can have (positive, each at most the
//     sum of the other two), semi-axes descending (to 0.1 %: a near-sphere's are equal but for
//     the measurement's error), Krumbein
//     sphericity in (0, 1], Wadell sphericity and roundness > 0 (measured on a discrete surface,
//     they may pass 1 by the measurement's error).
// It does not judge whether the numbers are physically right: the tests do that. Fluid fields
// are checked for their layout only (they can be gigabytes); every other dataset named in a
// contract is read whole.
//
// Problems are collected, not thrown: each is one line "OBJECT: what is wrong", OBJECT being a
// path in the file ("/grains/volume"), a root attribute ("attribute 'creator'") or the file
// beside it ("grains.vdb"), so that one pass names every problem of a file.
#pragma once

#include <string>
#include <vector>

namespace idem::io {

class Context;

struct ContractReport {
  std::string path;
  std::string schema;          // the root `schema` attribute; "" when absent
  std::string schema_version;  // the root `schema_version` attribute; "" when absent
  bool opened = false;         // false: not an HDF5 file that opens (problems[0] says why)
  std::vector<std::string> problems;  // one line each, in the order found
  bool ok() const { return opened && problems.empty(); }
};

// Checks one file. Never throws for what is in the file: every problem becomes a line of the
// report (an unexpected HDF5 failure while reading included).
ContractReport check_file(const std::string& path);

// The schemas check_file knows, in the order of the list above.
const std::vector<std::string>& checked_schemas();

// The check-files tool: checks every input, prints on stdout "FILE: ok (SCHEMA VERSION)" or one
// line "FILE: OBJECT: problem" per problem, and throws SchemaError (exit 2) naming how many files
// break their contract when any does.
void run_check_files(Context& ctx);

}  // namespace idem::io
