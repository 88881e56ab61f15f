// The pressure Poisson equation of the projection (paper eq. 25): L φ = b on the cells, where
// L = D·G is the product of the staggered divergence and gradient, i.e. the standard 7-point
// Laplacian with the boundary closures of each face:
//   wall, slip  ∂φ/∂n = 0 at the face (the normal velocity there is prescribed)  — Neumann
//   outlet      φ = 0 at the face (ghost φ_{-1} = −φ_0)                           — Dirichlet
//   periodic    wrap
//
// FftPoisson diagonalises L exactly with FFTW's real-to-real transforms, per axis:
//   periodic / periodic  R2HC → HC2R              λ_k = −(2 − 2cos(2πk/n))/h²
//   Neumann  / Neumann   REDFT10 → REDFT01 (DCT-II/III)   λ_k = −(2 − 2cos(πk/n))/h²
//   Dirichlet/ Dirichlet RODFT10 → RODFT01 (DST-II/III)   λ_k = −(2 − 2cos(π(k+1)/n))/h²
//   Neumann  / Dirichlet REDFT11 (DCT-IV, its own inverse) λ_k = −(2 − 2cos(π(k+½)/n))/h²
//   Dirichlet/ Neumann   RODFT11 (DST-IV)                  same λ_k
// so every combination of face types idem offers is solved directly, to round-off, in
// O(N log N); no iterative fallback is needed on this uniform grid. When every axis is Neumann
// or periodic, L is singular: the mean of b (round-off, by the boundary-flux check of
// FluidOptions::check) is dropped and φ has zero mean.
//
// Two direct solvers share these transforms. "fft" (the default) transforms along x and y only
// and solves, for each (x, y) mode, the tridiagonal system along z with precomputed Thomas
// factors (Schumann & Sweet's FFT + tridiagonal method): the same exact discrete solve with one
// transform pass fewer; when z is periodic it transforms along z too. "fft3" always transforms
// along all three axes. With walls at both ends of x, "fft" computes the DCT-II/III pair along x
// through a real FFT of the even–odd reordered lines (Makhoul 1980): the values of FFTW's
// REDFT10/01, without the scratch buffer FFTW's r2r plans allocate on every execution.
//
// FFTW plans are made once per solver (FFTW_ESTIMATE by default: the same plan, hence bit-for-bit
// the same results, every run; FFTW_MEASURE times candidates and may pick a different plan from
// run to run). Plan creation is serialised by a process-wide mutex (FFTW's planner is not
// thread-safe); execution runs FFTW's threads on TBB's pool (fftw_threads_set_callback), so
// --threads governs it too, and each output value is computed by one thread: the result does
// not depend on scheduling.
//
// CgPoisson solves the same discrete system with Jacobi-preconditioned conjugate gradients, to
// a relative residual; it exists to cross-check the transforms and as the fallback a future
// non-uniform or masked operator will need.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "idem/cfd/grid.hpp"

namespace idem::cfd {

// The closure of the Laplacian at the low and high face of one axis.
enum class PoissonAxis { kPeriodic, kNeumannNeumann, kDirichletDirichlet, kNeumannDirichlet, kDirichletNeumann };

// The per-axis closures implied by the face types (outlet: Dirichlet; wall, slip: Neumann).
std::array<PoissonAxis, 3> poisson_axes(const Boundaries& boundaries);

class PoissonSolver {
 public:
  virtual ~PoissonSolver() = default;
  // The right-hand side, n_x·n_y·n_z values in [z][y][x] order (x fastest); solve() replaces it
  // with φ. The buffer stays valid for the solver's lifetime.
  virtual double* rhs() = 0;
  virtual void solve() = 0;
  // Iterations of the last solve (1 for the direct solver).
  virtual int iterations() const { return 1; }
  // True when L has a null space (constants) and φ is returned with zero mean.
  virtual bool singular() const = 0;

  // kind: a name of pressure_solvers() (options.hpp; ConfigError otherwise); planner: one of
  // fft_planners() (FFTW).
  static std::unique_ptr<PoissonSolver> create(const std::string& kind, const Grid& grid,
                                               const std::array<PoissonAxis, 3>& axes,
                                               const std::string& planner = "estimate",
                                               double cg_tolerance = 1e-12);
};

// The eigenvalue λ_k (1/m²) of the 1D second difference with closure `axis`, n cells of size h.
double poisson_eigenvalue(PoissonAxis axis, int k, int n, double h);

// Applies L to φ (both [z][y][x], n values) with the closures `axes`: for tests and for CG.
void apply_laplacian(const Grid& grid, const std::array<PoissonAxis, 3>& axes, const double* phi,
                     double* out);

}  // namespace idem::cfd
