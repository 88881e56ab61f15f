// Internal to lib/cfd: the loops over boxes of grid indices and the maximum that the solver's
// pieces (solver.hpp) share.
//
// A box is [lo, hi) in (i, j, k), hi exclusive, in the global indices of the padded layout
// (grid.hpp). parallel_box runs the z planes as TBB tasks, so `f` must write only what belongs to
// its own (i, j, k); serial_box is for the boundary planes and other small boxes.
#pragma once

#include <tbb/parallel_for.h>

#include <array>
#include <cstddef>

namespace idem::cfd::detail {

// The NaN-propagating maximum: once a NaN is seen, it stays (std::max would drop it or not,
// depending on the order of the operands).
inline double nan_max(double m, double a) { return (a > m || a != a) ? a : m; }

// Calls f(i, j, k) over the box [lo, hi), z planes in parallel.
template <class F>
void parallel_box(const std::array<int, 3>& lo, const std::array<int, 3>& hi, F f) {
  if (hi[0] <= lo[0] || hi[1] <= lo[1] || hi[2] <= lo[2]) return;
  tbb::parallel_for(lo[2], hi[2], [&](int k) {
    for (int j = lo[1]; j < hi[1]; ++j)
      for (int i = lo[0]; i < hi[0]; ++i) f(i, j, k);
  });
}

// Calls row(m0, count) for each x row of the box, z planes in parallel: m0 = index(lo[0], j, k)
// the row's first value in the padded layout, count = hi[0] − lo[0] values along x (for the
// loops that vectorise along a row).
template <class Index, class Row>
void parallel_rows(const std::array<int, 3>& lo, const std::array<int, 3>& hi, Index index, Row row) {
  if (hi[0] <= lo[0] || hi[1] <= lo[1] || hi[2] <= lo[2]) return;
  const int count = hi[0] - lo[0];
  tbb::parallel_for(lo[2], hi[2], [&](int k) {
    for (int j = lo[1]; j < hi[1]; ++j) row(index(lo[0], j, k), count);
  });
}

// Same, serially, in (k, j, i) order.
template <class F>
void serial_box(const std::array<int, 3>& lo, const std::array<int, 3>& hi, F f) {
  for (int k = lo[2]; k < hi[2]; ++k)
    for (int j = lo[1]; j < hi[1]; ++j)
      for (int i = lo[0]; i < hi[0]; ++i) f(i, j, k);
}

}  // namespace idem::cfd::detail
