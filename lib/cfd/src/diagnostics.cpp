// The diagnostics and per-cell queries of solver.hpp: the velocity maxima (which also set the
// Courant number and find the components that stay zero), the divergence, the kinetic energy, the
// cell-centred fields for output, and the pressure, pressure gradient and viscous force density
// of a cell for the coupling.
//
// Reductions are exact in any order (maxima, NaN-propagating) or formed per z plane and added in
// plane order (sums), so they give the same bits at any thread count and, through SlabComm, at
// any rank count.
#include "idem/cfd/solver.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <limits>
#include <stdexcept>
#include <vector>

#include "grid_loops.hpp"
#include "idem/core/strings.hpp"
#include "slab_comm.hpp"

namespace idem::cfd {

using detail::nan_max;
using detail::parallel_box;

namespace {

// The largest |u| over the faces i < nx, j < ny of plane k; NaN when the sum of those |u| in
// (j, i) order is not finite (a NaN or an infinity among them, or a sum that overflows).
// With SSE2 the maximum runs in two lanes, exact in any order over finite values, beside a NaN
// detector Σ |u|·0 (NaN exactly when some |u| is a NaN or an infinity); the ordered sum itself
// is formed only when the maximum is so large that it might overflow.
double plane_max(const Field& u, int k, int nx, int ny) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
#if defined(__SSE2__)
  const __m128d sign = _mm_set1_pd(-0.0), zero = _mm_setzero_pd();
  __m128d vm = zero, vz = zero;
  double m = 0, z = 0;
  for (int j = 0; j < ny; ++j) {
    const double* row = u.data() + u.index(0, j, k);
    int i = 0;
    for (; i + 1 < nx; i += 2) {
      const __m128d a = _mm_andnot_pd(sign, _mm_loadu_pd(row + i));
      vm = _mm_max_pd(a, vm);
      vz = _mm_add_pd(vz, _mm_mul_pd(a, zero));
    }
    if (i < nx) {
      const double a = std::fabs(row[i]);
      m = a > m ? a : m;
      z += a * 0.0;
    }
  }
  double lanes_m[2], lanes_z[2];
  _mm_storeu_pd(lanes_m, vm);
  _mm_storeu_pd(lanes_z, vz);
  if (!(z + lanes_z[0] + lanes_z[1] == 0.0)) return kNaN;
  m = lanes_m[0] > m ? lanes_m[0] : m;
  m = lanes_m[1] > m ? lanes_m[1] : m;
  // A sum of n terms up to m stays below n·m·(1 + 2⁻⁵³)ⁿ: finite while m ≤ DBL_MAX / (2n).
  if (!(m > std::numeric_limits<double>::max() / (2.0 * nx * ny))) return m;
#endif
  double mx = 0, sum = 0;
  for (int j = 0; j < ny; ++j) {
    const double* row = u.data() + u.index(0, j, k);
    for (int i = 0; i < nx; ++i) {
      const double a = std::fabs(row[i]);
      mx = a > mx ? a : mx;
      sum += a;
    }
  }
  return std::isfinite(sum) ? mx : kNaN;
}

}  // namespace

std::array<double, 3> FluidSolver::max_abs_velocity() const {
  if (umax_valid_) return umax_;
  std::array<double, 3> out{};
  for (int c = 0; c < 3; ++c) {
    if (zero_component_[c]) continue;  // identically zero
    const Field& u = u_[c];
    std::array<int, 3> lo{0, 0, 0}, hi = n_;
    hi[c] = n_[c] + 1;
    clip(lo, hi);
    std::vector<double> plane(hi[2], 0.0);
    tbb::parallel_for(lo[2], hi[2], [&](int k) { plane[k] = plane_max(u, k, hi[0], hi[1]); });
    double m = 0;
    for (double v : plane) m = nan_max(m, v);
    out[c] = m;
  }
  slabs_->reduce_max(out.data(), 3);  // every component, zero ones too: the ranks agree on which they are
  for (int c = 0; c < 3; ++c) out[c] = nan_max(wall_speed_[c], out[c]);
  umax_ = out;
  umax_valid_ = true;
  return out;
}

void FluidSolver::update_zero_components() {
  umax_valid_ = false;
  zero_component_ = {false, false, false};  // measure every component afresh
  const auto m = max_abs_velocity();
  for (int c = 0; c < 3; ++c)
    zero_component_[c] = !active_[c] && accel_[c] == 0.0 && wall_speed_[c] == 0.0 && !constraint_ && m[c] == 0.0;
}

double FluidSolver::max_velocity() const {
  const auto m = max_abs_velocity();
  return nan_max(nan_max(m[0], m[1]), m[2]);
}

double FluidSolver::max_divergence() const {
  std::vector<double> plane(n_[2], 0.0);
  tbb::parallel_for(kb_, ke_, [&](int k) {
    double mx = 0;
    for (int j = 0; j < n_[1]; ++j)
      for (int i = 0; i < n_[0]; ++i) {
        const std::ptrdiff_t m = p_.index(i, j, k);
        double div = 0;
        for (int c = 0; c < 3; ++c) div += (u_[c][m + u_[c].stride(c)] - u_[c][m]) * ih_[c];
        mx = nan_max(mx, std::fabs(div));
      }
    plane[k] = mx;
  });
  double mx = 0;
  for (double v : plane) mx = nan_max(mx, v);
  slabs_->reduce_max(&mx, 1);
  return mx;
}

double FluidSolver::kinetic_energy() const {
  std::vector<double> plane(ke_ - kb_, 0.0);
  tbb::parallel_for(kb_, ke_, [&](int k) {
    double s = 0;
    for (int j = 0; j < n_[1]; ++j)
      for (int i = 0; i < n_[0]; ++i) {
        const std::ptrdiff_t m = p_.index(i, j, k);
        for (int c = 0; c < 3; ++c) {
          const double v = 0.5 * (u_[c][m] + u_[c][m + u_[c].stride(c)]);
          s += v * v;
        }
      }
    plane[k - kb_] = s;
  });
  return 0.5 * options_.density * grid_.cell_volume() * slabs_->ordered_sum(plane);
}

void FluidSolver::cell_velocities(std::vector<double>& out) const {
  const int nx = n_[0], ny = n_[1];
  out.resize(static_cast<std::size_t>(nx) * ny * (ke_ - kb_) * 3);
  parallel_box({0, 0, kb_}, {n_[0], n_[1], ke_}, [&](int i, int j, int k) {
    const std::ptrdiff_t m = p_.index(i, j, k);
    double* o = &out[((static_cast<std::size_t>(k - kb_) * ny + j) * nx + i) * 3];
    for (int c = 0; c < 3; ++c) o[c] = 0.5 * (u_[c][m] + u_[c][m + u_[c].stride(c)]);
  });
  slabs_->gather_cells(out, 3, grid_.cell_count());
}

double FluidSolver::pressure(int i, int j, int k) const {
  const auto x = grid_.cell_centre(i, j, k);
  double hydro = 0;
  for (int a = 0; a < 3; ++a) hydro += g_closed_[a] * (x[a] - x_ref_[a]);
  return options_.density * (p_(i, j, k) + hydro);
}

void FluidSolver::cell_pressures(std::vector<double>& out) const {
  const int nx = n_[0], ny = n_[1];
  out.resize(static_cast<std::size_t>(nx) * ny * (ke_ - kb_));
  parallel_box({0, 0, kb_}, {n_[0], n_[1], ke_}, [&](int i, int j, int k) {
    out[(static_cast<std::size_t>(k - kb_) * ny + j) * nx + i] = pressure(i, j, k);
  });
  slabs_->gather_cells(out, 1, grid_.cell_count());
}

std::array<double, 3> FluidSolver::pressure_gradient(int i, int j, int k) const {
  std::array<double, 3> g{};
  const int idx[3] = {i, j, k};
  const std::ptrdiff_t m = p_.index(i, j, k);
  for (int a = 0; a < 3; ++a) {
    g[a] = options_.density * g_closed_[a];
    if (!active_[a]) continue;
    const std::ptrdiff_t s = p_.stride(a);
    // The gradients on the cell's two faces along a; a wall face carries none (its normal
    // velocity is prescribed), so the other face's is used there.
    auto face_ok = [&](int face) {
      if (periodic_[a]) return true;
      if (face == 0) return options_.boundaries[face_index(a, 0)].type == BoundaryType::kOutlet;
      if (face == n_[a]) return options_.boundaries[face_index(a, 1)].type == BoundaryType::kOutlet;
      return true;
    };
    double sum = 0;
    int count = 0;
    if (face_ok(idx[a])) {
      sum += (p_[m] - p_[m - s]) * ih_[a];
      ++count;
    }
    if (face_ok(idx[a] + 1)) {
      sum += (p_[m + s] - p_[m]) * ih_[a];
      ++count;
    }
    if (count) g[a] += options_.density * sum / count;
  }
  return g;
}

std::array<double, 3> FluidSolver::viscous_force_density(int i, int j, int k) const {
  if (distributed() && (k < kb_ || k >= ke_ || (k == ke_ - 1 && !high_end())))
    throw std::logic_error(cat("cfd::FluidSolver::viscous_force_density: cell plane ", k, " is not one rank ", rank_,
                               " can evaluate (its planes ", kb_, " to ", ke_ - 2,
                               "; the last one needs two planes above it)"));
  std::array<double, 3> f{};
  const int idx[3] = {i, j, k};
  const double mu = options_.dynamic_viscosity();
  for (int c = 0; c < 3; ++c) {
    const Field& u = u_[c];
    const std::ptrdiff_t sc = u.stride(c);
    auto laplacian = [&](std::ptrdiff_t m) {
      double lap = 0;
      for (int a = 0; a < 3; ++a) {
        if (!active_[a]) continue;
        const std::ptrdiff_t s = u.stride(a);
        lap += (u[m + s] - 2.0 * u[m] + u[m - s]) * ih2_[a];
      }
      return lap;
    };
    // The Laplacian on the cell's two faces normal to c, where the momentum equation holds
    // (not on wall or outlet faces); a periodic face n_c is face 0.
    const std::ptrdiff_t m = u.index(i, j, k);
    double sum = 0;
    int count = 0;
    for (int side = 0; side < 2; ++side) {
      const int face = idx[c] + side;
      std::ptrdiff_t q = m + side * sc;
      if (periodic_[c]) {
        if (face == n_[c]) q -= static_cast<std::ptrdiff_t>(n_[c]) * sc;
      } else if (face == 0 || face == n_[c]) {
        continue;
      }
      sum += laplacian(q);
      ++count;
    }
    f[c] = count ? mu * sum / count : 0.0;
  }
  return f;
}

std::array<double, 3> FluidSolver::force_density(int i, int j, int k) const {
  const auto g = pressure_gradient(i, j, k);
  const auto v = viscous_force_density(i, j, k);
  return {-g[0] + v[0], -g[1] + v[1], -g[2] + v[2]};
}

}  // namespace idem::cfd
