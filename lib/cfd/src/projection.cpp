// The projection of solver.hpp (Chorin 1968; Le & Moin 1991; paper eqs. 24–25): with τ the
// stage's α Δt, solve L φ = ∇·u*/τ (the pressure solver's Laplacian with the boundaries'
// closures: Neumann at walls and slip faces, Dirichlet p' = 0 at outlets) and set
// u = u* − τ ∇φ on every face the momentum equation or an outlet owns, so that ∇·u = 0 to
// round-off; φ is the kinematic modified pressure p'/ρ. project() is the same with τ = 1 for a
// velocity set from outside, keeping the last pressure.
//
// On the slabs the right-hand side and the solution are this rank's planes in the distributed
// solver's buffer (MpiFftPoisson, the serial "fft" solver's bits).
#include "idem/cfd/solver.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <functional>
#include <utility>

#include "grid_loops.hpp"
#include "idem/cfd/poisson_mpi.hpp"
#include "idem/core/timer.hpp"
#include "slab_comm.hpp"

namespace idem::cfd {

using detail::serial_box;

namespace {

// One row of ∇·u*/τ: out[i] = (ux[i + sx] − ux[i]) w_x + (uy[i + sy] − uy[i]) w_y + (uz[i + sz] − uz[i]) w_z.
// The arrays are distinct (restrict), so that the loop vectorises without run-time overlap checks.
void divergence_row(double* __restrict out, const double* __restrict ux, const double* __restrict uy,
                    const double* __restrict uz, std::ptrdiff_t sx, std::ptrdiff_t sy, std::ptrdiff_t sz, double wx,
                    double wy, double wz, int nx) {
  for (int i = 0; i < nx; ++i)
    out[i] = (ux[i + sx] - ux[i]) * wx + (uy[i + sy] - uy[i]) * wy + (uz[i + sz] - uz[i]) * wz;
}

// One row of u = u* − τ ∇φ along the component's axis: row[i] −= f (p[i] − p[i − s]).
void gradient_row(double* __restrict row, const double* __restrict p, std::ptrdiff_t s, double f, int count) {
  for (int i = 0; i < count; ++i) row[i] -= f * (p[i] - p[i - s]);
}

}  // namespace

void FluidSolver::project_with(double tau) {
  umax_valid_ = false;
  const int nx = n_[0], ny = n_[1];
  double* b = poisson_rhs();
  const double inv_tau = 1.0 / tau;
  slabs_->halo(u_[2]);  // the divergence of this rank's last plane needs the face above it
  // ∇·u*/τ into the solver's buffer, row by row (x fastest in both layouts).
  const double* uc[3] = {u_[0].data(), u_[1].data(), u_[2].data()};
  const std::ptrdiff_t sc[3] = {u_[0].stride(0), u_[1].stride(1), u_[2].stride(2)};
  const double w[3] = {active_[0] ? ih_[0] * inv_tau : 0.0, active_[1] ? ih_[1] * inv_tau : 0.0,
                       active_[2] ? ih_[2] * inv_tau : 0.0};
  tbb::parallel_for(kb_, ke_, [&](int k) {
    for (int j = 0; j < ny; ++j) {
      const std::ptrdiff_t m0 = p_.index(0, j, k);
      double* out = b + (static_cast<std::size_t>(k - kb_) * ny + j) * nx;
      divergence_row(out, uc[0] + m0, uc[1] + m0, uc[2] + m0, sc[0], sc[1], sc[2], w[0], w[1], w[2], nx);
    }
  });
  poisson_solve();
  tbb::parallel_for(kb_, ke_, [&](int k) {
    for (int j = 0; j < ny; ++j)
      std::copy_n(b + (static_cast<std::size_t>(k - kb_) * ny + j) * nx, nx, p_.data() + p_.index(0, j, k));
  });
  fill_pressure_ghosts();
  // u = u* − τ ∇φ on every face the momentum equation or an outlet owns.
  for (int c = 0; c < 3; ++c) {
    if (!active_[c]) continue;
    Field& u = u_[c];
    const std::ptrdiff_t s = u.stride(c);
    const double f = tau * ih_[c];
    std::array<int, 3> lo{0, 0, 0}, hi = n_;
    const bool out_lo = options_.boundaries[face_index(c, 0)].type == BoundaryType::kOutlet;
    const bool out_hi = options_.boundaries[face_index(c, 1)].type == BoundaryType::kOutlet;
    if (!periodic_[c] && !out_lo) lo[c] = 1;
    if (out_hi) hi[c] = n_[c] + 1;
    clip(lo, hi);
    if (hi[0] <= lo[0] || hi[1] <= lo[1] || hi[2] <= lo[2]) continue;
    double* ud = u.data();
    const double* pd = p_.data();
    detail::parallel_rows(lo, hi, [&](int i, int j, int k) { return u.index(i, j, k); },
                          [&](std::ptrdiff_t m0, int count) { gradient_row(ud + m0, pd + m0, s, f, count); });
    if (periodic_[c]) {
      std::array<int, 3> plo{0, 0, 0}, phi = n_;
      phi[c] = 1;
      clip(plo, phi);  // (c is never z when distributed)
      const std::ptrdiff_t top = static_cast<std::ptrdiff_t>(n_[c]) * s;
      serial_box(plo, phi, [&](int i, int j, int k) {
        const std::ptrdiff_t m = u.index(i, j, k);
        u[m + top] = u[m];
      });
    }
  }
}

void FluidSolver::set_velocity(const std::function<std::array<double, 3>(const std::array<double, 3>&)>& velocity) {
  for (int c = 0; c < 3; ++c) {
    std::array<int, 3> lo{0, 0, 0}, hi = n_;
    hi[c] = n_[c] + 1;
    clip(lo, hi);
    serial_box(lo, hi, [&](int i, int j, int k) {
      u_[c](i, j, k) = velocity(grid_.face_centre(c, i, j, k))[c];
    });
  }
  project();
}

void FluidSolver::project() {
  zero_component_ = {false, false, false};  // the velocity may have changed anywhere
  apply_face_bcs();
  Field keep = p_;  // a projection with τ = 1 gives no pressure; keep the last one
  project_with(1.0);
  p_ = std::move(keep);
  fill_pressure_ghosts();
  fill_ghosts();
  update_zero_components();
}

double* FluidSolver::poisson_rhs() { return mpi_poisson_ ? mpi_poisson_->rhs() : poisson_->rhs(); }

void FluidSolver::poisson_solve() {
  const Timer timer;
  if (mpi_poisson_) mpi_poisson_->solve();
  else poisson_->solve();
  times_.poisson += timer.seconds();
}

}  // namespace idem::cfd
