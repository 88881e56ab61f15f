// Internal to lib/cfd: the pieces the serial and the distributed FFT + tridiagonal Poisson solvers
// share (poisson.cpp, poisson_mpi.cpp): FFTW's planner lock and threads, the closures' sides, and
// the transforms along x and y of a stack of [y][x] planes.
#pragma once

#include <fftw3.h>

#include <array>
#include <mutex>
#include <vector>

#include "idem/cfd/grid.hpp"
#include "idem/cfd/poisson.hpp"

namespace idem::cfd::detail {

inline bool is_dirichlet_lo(PoissonAxis a) {
  return a == PoissonAxis::kDirichletDirichlet || a == PoissonAxis::kDirichletNeumann;
}
inline bool is_dirichlet_hi(PoissonAxis a) {
  return a == PoissonAxis::kDirichletDirichlet || a == PoissonAxis::kNeumannDirichlet;
}

// FFTW's planner is not thread-safe: every plan in the process is made under this lock.
std::mutex& planner_mutex();
// FFTW's threads, run as TBB tasks (once per process; call under planner_mutex()).
void init_fftw_threads();

// The Thomas factors of mode (i, j)'s tridiagonal system along z (off-diagonals a = 1/h_z²,
// diagonal λ_x,i + λ_y,j − 2a with the z closures: Neumann +a, Dirichlet −a at an end), for k in
// [0, nz) at inv[k·stride] and cp[k·stride]. The null mode (λ = 0 with no Dirichlet end along z)
// has φ_0 = 0 in place of its first row; returns whether this mode is it.
bool thomas_factors(const Grid& grid, const std::array<PoissonAxis, 3>& axes, int i, int j, double* inv, double* cp,
                    std::size_t stride);

// The forward and backward transforms along x and y (each axis by its closure's real-to-real
// kind) of `planes` planes of nx × ny values, [plane][y][x], in place in `buf` (fftw_malloc'ed,
// planes·nx·ny values). With walls at both ends of x the DCT-II/III pair goes through a real FFT
// of the even–odd reordered lines (Makhoul 1980). backward(forward(b)) = b / scale(). (FFTW may
// plan another algorithm for another number of planes, so a plane's result can differ in the
// last bits with the stack it is in.)
class PlaneTransforms {
 public:
  PlaneTransforms(int nx, int ny, int planes, const std::array<PoissonAxis, 3>& axes, unsigned flags, double* buf);
  ~PlaneTransforms();
  PlaneTransforms(const PlaneTransforms&) = delete;
  PlaneTransforms& operator=(const PlaneTransforms&) = delete;

  void forward();
  void backward();
  // 1 / (the normalisation of a forward–backward pair).
  double scale() const { return scale_; }

 private:
  void dct2_x();
  void dct3_x();

  int nx_ = 1;
  std::size_t n_ = 0;
  double* buf_ = nullptr;
  bool dct_x_ = false;
  double* work_ = nullptr;
  fftw_plan r2hc_ = nullptr, hc2r_ = nullptr;
  std::vector<double> cos_, sin_;
  fftw_plan fwd_ = nullptr, bwd_ = nullptr;
  int rank_ = 0;
  double scale_ = 1.0;
};

}  // namespace idem::cfd::detail
