// Internal to lib/cfd: the messages between the ranks of a fluid split into z-slabs
// (FluidDistribution::kSlabs, solver.hpp).
//
// Rank r holds the cell planes [plane_begin, plane_end) of every field, with one ghost plane on
// each side (Field's z window). SlabComm is everything the solver exchanges across the cuts:
//   - the halo: the ghost planes plane_begin − 1 and plane_end from the neighbours' own planes;
//   - the NaN-propagating maximum and the plane-ordered sum over the ranks (the serial values);
//   - the gathers of whole fields and of cell values on rank 0 (output, checkpoints);
//   - the Crank–Nicolson line solves along z, whose Thomas recurrences run across the ranks.
// On one rank every exchange is a no-op (or the identity) and nothing touches MPI.
//
// Messages. The point-to-point messages travel on a duplicate of MPI_COMM_WORLD that this class
// owns, so no other module's messages can match them, and each kind has its own tag (Tag). Two
// messages of one kind between the same two ranks are received in the order they were sent (MPI's
// non-overtaking rule); every receive names its source and tag, so a tag per kind suffices, also
// for the z-line pipeline's one message per y row. Collectives (the reductions, and the gathers of
// mpi::gather_ranks on MPI_COMM_WORLD) do not match point-to-point messages at all.
//
// Every call is collective over the ranks, in the same order on each (the solver's contract).
#pragma once

#include <mpi.h>

#include <array>
#include <cstddef>
#include <vector>

#include "idem/cfd/grid.hpp"
#include "idem/cfd/solver.hpp"
#include "line_solver.hpp"

namespace idem::cfd::detail {

class SlabComm {
 public:
  // The point-to-point message kinds: each has its own tag, assigned by the enumeration.
  enum class Tag : int {
    kHaloDown,       // a rank's first plane, into the ghost plane above the rank below
    kHaloUp,         // a rank's last plane, into the ghost plane below the rank above
    kLinesForward,   // z lines, forward sweep: a y row of the rank's last plane, to the rank above
    kLinesBackward,  // z lines, backward sweep: a y row of the rank's first plane, to the rank below
  };

  struct Place {
    int rank = 0, ranks = 1;
  };
  // This process's rank and the number of ranks in MPI_COMM_WORLD; std::logic_error when MPI is
  // not initialised.
  static Place world();

  // The slab [plane_begin, plane_end) of rank `place.rank` in a grid of `planes` cell planes.
  // With more than one rank: collective, duplicates MPI_COMM_WORLD. The seconds spent in
  // exchanges are added to times.halo, in reductions and gathers of sums to times.reduce; the
  // caller keeps `times` alive as long as this object.
  SlabComm(Place place, int plane_begin, int plane_end, int planes, FluidTimes& times);
  ~SlabComm();
  SlabComm(const SlabComm&) = delete;
  SlabComm& operator=(const SlabComm&) = delete;

  // Exchanges f's ghost planes plane_begin − 1 and plane_end with the neighbours' own planes
  // (whole padded planes). The end ranks' outer ghost planes are the boundary conditions',
  // untouched.
  void halo(Field& f) const;
  // The smallest v over the ranks.
  int min_over_ranks(int v) const;
  // The NaN-propagating maximum of v[0 … n) over the ranks, in place.
  void reduce_max(double* v, int n) const;
  // Σ of the per-plane values of this rank's planes (plane_begin … in order), added over all
  // planes in plane order: the serial sum.
  double ordered_sum(const std::vector<double>& planes) const;
  // The field's planes in the serial padded layout (planes −1 … n_z + 1) on rank 0, empty on
  // the others.
  std::vector<double> gather_field(const Field& f) const;
  // The cell-centred [z][y][x] values (`per_cell` doubles each) of this rank's planes, gathered
  // in plane order on rank 0 (`cells` cells in all), emptied on the others.
  void gather_cells(std::vector<double>& local, std::size_t per_cell, std::size_t cells) const;
  // The serial solve_lines along z of d's lines over the box [lo, hi) (every x in [lo_x, hi_x)
  // at every y row in [lo_y, hi_y); line row i is plane lo_z + i, f.n rows), the rows split over
  // the ranks: the forward sweep takes the row below this rank's first from the rank below (into
  // the ghost plane) and passes its last row up; the backward sweep takes the row above its last
  // from above and passes its first down. Pipelined over the y rows, so the ranks overlap. Not
  // cyclic (a periodic z is not split).
  void solve_z_lines(const LineFactors& f, Field& d, const std::array<int, 3>& lo, const std::array<int, 3>& hi) const;

 private:
  int rank_ = 0, ranks_ = 1;
  int kb_ = 0, ke_ = 0, nz_ = 0;
  int below_ = MPI_PROC_NULL, above_ = MPI_PROC_NULL;  // the neighbours (MPI_PROC_NULL at the ends)
  MPI_Comm comm_ = MPI_COMM_NULL;
  FluidTimes* times_;
};

}  // namespace idem::cfd::detail
