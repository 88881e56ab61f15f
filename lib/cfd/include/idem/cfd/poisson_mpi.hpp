// The pressure Poisson equation over MPI ranks (issue 8): the cells split into z-slabs, each rank
// holding the planes [z0, z0 + nz_local) of the [z][y][x] right-hand side.
//
// The method is the serial "fft" solver's (poisson.hpp: transforms along x and y, then for each
// (x, y) mode the tridiagonal system along z by precomputed Thomas factors), distributed as
//   1. the x and y transforms of the rank's own planes (the serial solver's transforms);
//   2. FFTW's MPI transpose (fftw_mpi_plan_transpose) of the nz × (nx·ny) array, distributed by z
//      planes, into the (nx·ny) × nz array distributed by modes: each rank now holds whole z lines;
//   3. the tridiagonal solve of each of its modes (the serial factors, the serial arithmetic);
//   4. the transpose back and the inverse transforms.
// Two all-to-all exchanges of the field per solve; no iteration. The result is the serial
// solver's to round-off (FFTW may plan the transforms of a few planes differently from those of
// all of them; tests/unit/cfd/test_poisson_mpi.cpp measures it).
//
// Every closure of poisson.hpp along x and y; along z every closure but periodic (ConfigError: the
// serial solver transforms a periodic z, which a z-slab distribution would have to transpose
// first). A rank may hold no plane or no mode when there are more ranks than planes or modes.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "idem/cfd/grid.hpp"
#include "idem/cfd/poisson.hpp"

namespace idem::cfd {

class MpiFftPoisson {
 public:
  // Over MPI_COMM_WORLD (MPI initialised); collective.
  MpiFftPoisson(const Grid& grid, const std::array<PoissonAxis, 3>& axes, const std::string& planner = "estimate");
  ~MpiFftPoisson();
  MpiFftPoisson(const MpiFftPoisson&) = delete;
  MpiFftPoisson& operator=(const MpiFftPoisson&) = delete;

  // This rank's planes: z0() … z0() + nz_local() − 1.
  int z0() const;
  int nz_local() const;
  // The right-hand side of this rank's planes, nz_local·ny·nx values [z − z0][y][x]; solve()
  // replaces it with φ there. Valid for the solver's lifetime.
  double* rhs();
  // Collective.
  void solve();
  // True when L has a null space (constants): φ is returned with zero mean.
  bool singular() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace idem::cfd
