// The run file of a fluid run (docs/file-formats.md): an H5MD 1.1 file whose /fields/fluid holds
// snapshots of the fluid, and an XDMF 3 file beside it so that ParaView opens the snapshots.
//
//   /h5md                       version [1, 1], author, creator
//   /fields/fluid/velocity      step [F], time [F] (s), value [F][n_z][n_y][n_x][3] (m/s)
//   /fields/fluid/pressure      step, time, value [F][n_z][n_y][n_x] (Pa, hydrostatic included)
//   /fields/fluid/void_fraction step, time, value [F][n_z][n_y][n_x] (1: all fluid)
//       each group and its value carry `origin` (centre of the first cell, m, x y z) and
//       `spacing` (m, x y z)
//   /observables/fluid/{kinetic_energy (J), max_divergence (1/s), max_velocity (m/s)}
//   /particles/grains/{position,orientation,velocity,angular_velocity}/{step,time,value},
//   /observables/kinetic_energy_{x,z}: the grain groups of the run contract, with zero grains
//       (value [F][0][3]; energies 0 J: the sum over no grains), so that readers of runs work
//       on fluid-only runs unchanged
//
// Frames are appended as they come (chunked, compressed, extendable datasets), into a file
// created under a temporary name; commit() renames it and then writes NAME.xdmf beside it
// (a 3DCoRectMesh whose points are the cell centres, ORIGIN_DXDYDZ geometry, one HyperSlab
// per frame and field, in a Temporal collection), also atomically.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "idem/cfd/grid.hpp"
#include "idem/io/h5.hpp"
#include "idem/io/schema.hpp"

namespace idem::cfd {

class FluidSolver;

// Schema of run files (root attribute `schema`); H5MD 1.1 inside.
inline constexpr const char* kRunSchema = schema::kRun.name;
inline constexpr const char* kRunSchemaVersion = schema::kRun.version;

class FluidRunWriter {
 public:
  // Creates `path` (under a temporary name) with the root attributes of `info`.
  FluidRunWriter(const std::string& path, const h5::FileInfo& info, const Grid& grid,
                 const Boundaries& boundaries);
  // Fields only, into a run file that someone else creates and commits (a coupled run's, whose
  // /h5md, /particles and grain observables its DEM writes): /fields/fluid and
  // /observables/fluid. finish() closes them; write_xdmf() once the file has its final name.
  FluidRunWriter(h5::File& file, const std::string& path, const Grid& grid);
  ~FluidRunWriter();
  FluidRunWriter(const FluidRunWriter&) = delete;
  FluidRunWriter& operator=(const FluidRunWriter&) = delete;

  // Appends the solver's present state as a frame (its step count and time). `solid_fraction`
  // ([k][j][i], x fastest; one per cell) gives the void fraction 1 − solid; without it every cell
  // is fluid.
  void write_frame(const FluidSolver& solver, const std::vector<double>* solid_fraction = nullptr);
  // On the ranks other than rank 0 of a distributed solver: the collective calls write_frame makes
  // (the gathers and reductions), in its order, without writing.
  static void take_part(const FluidSolver& solver);
  double last_time() const { return times_.empty() ? -1.0 : times_.back(); }
  // A checkpoint's copy of the frames written so far (into group `g`, one dataset per frame and
  // field), and their re-writing into a fresh writer when the run restarts (the same values).
  void save_frames(const h5::Group& g) const;
  void restore_frames(const h5::Group& g);
  int frames() const { return static_cast<int>(times_.size()); }
  // Completes the file, renames it to its final name and writes the .xdmf beside it.
  void commit();
  // Fields-only mode: closes the series (before the owner commits the file), and writes the
  // .xdmf beside the committed file.
  void finish();
  void write_xdmf() const;

  // "dir/run.xdmf" for "dir/run.h5".
  static std::string xdmf_path(const std::string& h5_path);

 private:
  class Series;
  void create_series();
  std::string path_;
  Grid grid_;
  Boundaries boundaries_;
  std::unique_ptr<h5::File> owned_;  // the file, when this writer creates it
  h5::File* file_ = nullptr;
  std::unique_ptr<Series> velocity_, pressure_, void_fraction_, kinetic_energy_, max_divergence_, max_velocity_;
  std::vector<long> steps_;
  std::vector<double> times_;
  std::vector<double> buffer_;
};

// The XDMF 3 text for `frames` frames of a run file named `h5_name` (as the .xdmf refers to it).
std::string fluid_xdmf(const std::string& h5_name, const Grid& grid, const std::vector<double>& times);

}  // namespace idem::cfd
