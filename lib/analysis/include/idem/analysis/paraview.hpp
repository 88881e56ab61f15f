// A frame series of a run that ParaView opens, with either of its XDMF readers ("XDMF Reader",
// VTK's vtkXdmfReader, and the Xdmf3 readers):
//
//   RESULTS/RUN.xdmf         XDMF 3 text: a Temporal collection, one Uniform grid per frame, each a
//                            Polyvertex of the n grains (XYZ geometry), with point attributes
//                            velocity, angular_velocity, speed, initial_height and diameter;
//   RESULTS/RUN.paraview.h5  the data it points to (schema "idem/paraview-frames" 1.0):
//                            /time [F] (s), /initial_height [n] (m, z at frame 0),
//                            /grain_diameter [n] (m), /connectivity [n] (0 … n−1: vertex i
//                            is point i), and per frame f (six digits)
//                            /frames/f/{position, velocity, angular_velocity} [n][3] (m, m/s, rad/s)
//                            and /frames/f/speed [n] (m/s).
//
// Why a copy rather than HyperSlabs into the run file: the Xdmf3 readers (ParaView's default for
// .xdmf) cannot read HyperSlab items, and a results folder that holds its own data can be moved.
// The copy is the frames only (not the per-step observables): about n × 10 doubles per frame.
// Both files are written atomically, the .xdmf last.
#pragma once

#include <filesystem>
#include <string>

#include "idem/analysis/run_data.hpp"
#include "idem/io/h5.hpp"

namespace idem::analysis {

inline constexpr const char* kParaviewSchema = "idem/paraview-frames";
inline constexpr const char* kParaviewSchemaVersion = "1.0";

// Writes RESULTS/NAME.xdmf and RESULTS/NAME.paraview.h5 for `run` (NAME = run.name); `info`
// gives the root attributes of the .h5 (its schema is set here). Returns the .xdmf path.
std::filesystem::path write_paraview_series(const RunData& run, const std::filesystem::path& results,
                                            h5::FileInfo info);

// The XDMF text for `run`, naming its data file `data_file` (a path relative to the .xdmf).
std::string run_xdmf(const RunData& run, const std::string& data_file);

}  // namespace idem::analysis
