// Internal to lib/cfd: the line solves of the Crank–Nicolson diffusion (solver.hpp, "implicit").
//
// The approximately factorised viscous step solves (I − β L_a) x = r along every line of unknowns
// parallel to an axis a, L_a the 1D second difference with the line's end closures (the rows
// FluidSolver::build_viscous_lines derives from the ghost closures). The matrix is tridiagonal,
// or cyclic tridiagonal on a periodic axis, and the same for every line of a component along a:
// it is factored once per stage (factor_line) and the factors applied to many lines at once.
//
// Method: the Thomas algorithm (forward elimination with the pivots' inverses kept, then back
// substitution); a cyclic matrix by Sherman–Morrison (Numerical Recipes §2.7): the corners are
// folded into the first and last diagonal entries, the correction vector z = T⁻¹ (γ, 0, …, 0, α)
// is solved once at factoring, and each solve subtracts its multiple of z. A periodic line of two
// unknowns is the 2 × 2 system [[d, o], [o, d]], solved directly.
//
// All three solvers apply the same recurrences in the same order to every line, so a line gives
// the same bits whichever of them solves it; the distributed sweep along z (SlabComm::solve_z_lines)
// is the same recurrence again, split over the ranks.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace idem::cfd::detail {

// The factors of I − β L along one line of n unknowns.
struct LineFactors {
  int n = 0;
  bool cyclic = false;
  std::vector<double> lower, cp, inv;  // sub-diagonal, modified super-diagonal, 1/pivot
  std::vector<double> z;               // cyclic: T⁻¹ (γ, 0, …, 0, α)
  double top_right = 0, gamma = 1;     // cyclic corner β and γ
  double d2 = 0, o2 = 0;               // n = 2 cyclic: [[d2, o2], [o2, d2]]
  double denominator = 1;              // cyclic: 1 + z_0 + β z_{n−1}/γ
};

// Factors I − β L. rows: the n rows (lower, diagonal, upper) of L (1/m²); on a cyclic line row
// 0's "lower" and row n−1's "upper" are the corners L[0][n−1] and L[n−1][0].
LineFactors factor_line(const std::vector<std::array<double, 3>>& rows, bool cyclic, double beta);

// Solves one line in place: x[0], x[stride], …, x[(n−1)·stride] hold the right-hand side.
void solve_line(const LineFactors& f, double* x, std::ptrdiff_t stride);

// The most lines solve_line_block takes at once.
constexpr int kLineBlock = 16;

// Solves `count` ≤ kLineBlock lines that are contiguous along themselves (stride 1), line q
// starting at data + offsets[q] (lines along x). The sweeps run over the lines innermost, so the independent
// recurrences overlap in the pipeline instead of waiting on each other.
void solve_line_block(const LineFactors& f, double* data, const std::ptrdiff_t* offsets, int count);

// Solves `width` neighbouring lines at once, line q at x0 + q with its unknowns `stride` apart
// (lines along y or z, neighbours along x): the sweeps with the line index innermost, so that
// they vectorise. With `add` (an array of its own, same offsets as x0), each solution value x
// ends as x + add[same offset], added as soon as x is final (in the back substitution, or in the
// cyclic correction): the same sum as a pass after the solve, without the pass.
void solve_lines(const LineFactors& f, double* x0, std::ptrdiff_t stride, int width, const double* add = nullptr);

}  // namespace idem::cfd::detail
