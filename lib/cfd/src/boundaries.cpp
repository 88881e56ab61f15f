// The boundary closures of solver.hpp: the face values on the box's faces, the ghost values
// that carry the boundary conditions into the stencils, and the matching end rows of the
// Crank–Nicolson line operators.
//
//   face values (apply_face_bcs)  the normal component on the faces of the box: a wall's normal
//       velocity, zero on a slip face, the first interior face's value on an outlet (corrected by
//       the projection), face n = face 0 on a periodic axis.
//   velocity ghosts (fill_ghosts)  tangential ghosts: a no-slip wall moving at U takes the
//       quadratic extrapolation (8U − 6u₀ + u₁)/3 (2U − u₀ on a line of one cell), second order
//       at the wall; slip and outlet faces copy the first cell (zero normal gradient); periodic
//       axes wrap, and along the component's own axis face n repeats face 0. Then the halo.
//   pressure ghosts (fill_pressure_ghosts)  zero normal gradient at walls and slip faces, p' = 0
//       at an outlet face (the ghost is −p), periodic wrap. Then the halo.
//   viscous lines (build_viscous_lines)  the rows of the 1D second difference along each axis
//       with the same closures, homogeneous (δ = u* − u has fixed walls), for line_solver.hpp.
//
// Along z on the slabs the closures are the end ranks'; across z each rank closes its own planes.
#include "idem/cfd/solver.hpp"

#include "grid_loops.hpp"
#include "slab_comm.hpp"

namespace idem::cfd {

using detail::serial_box;

void FluidSolver::apply_face_bcs() {
  umax_valid_ = false;
  for (int c = 0; c < 3; ++c) {
    if (zero_component_[c]) continue;  // zero, and its boundary values are zero
    Field& u = u_[c];
    const std::ptrdiff_t s = u.stride(c);
    std::array<int, 3> lo{0, 0, 0}, hi = n_;
    lo[c] = 0;
    hi[c] = 1;  // one plane: index 0 along c
    const BoundaryCondition& blo = options_.boundaries[face_index(c, 0)];
    const BoundaryCondition& bhi = options_.boundaries[face_index(c, 1)];
    const std::ptrdiff_t top = static_cast<std::ptrdiff_t>(n_[c]) * s;  // face n_c from face 0
    // Along z the two faces are the end ranks'; across it, each rank's planes.
    const bool do_lo = c != 2 || low_end(), do_hi = c != 2 || high_end();
    if (c != 2) clip(lo, hi);
    serial_box(lo, hi, [&](int i, int j, int k) {
      const std::ptrdiff_t m = u.index(i, j, k);  // face 0 along c (an index only, off this rank's window)
      if (blo.type == BoundaryType::kPeriodic) {
        u[m + top] = u[m];
        return;
      }
      if (do_lo) {
        if (blo.type == BoundaryType::kOutlet)
          u[m] = n_[c] > 1 ? u[m + s] : u[m];
        else
          u[m] = blo.type == BoundaryType::kWall ? blo.velocity[c] : 0.0;
      }
      if (do_hi) {
        if (bhi.type == BoundaryType::kOutlet)
          u[m + top] = n_[c] > 1 ? u[m + top - s] : u[m + top];
        else
          u[m + top] = bhi.type == BoundaryType::kWall ? bhi.velocity[c] : 0.0;
      }
    });
  }
}

void FluidSolver::fill_ghosts() {
  for (int c = 0; c < 3; ++c) {
    if (zero_component_[c]) continue;  // its ghosts are zero too
    Field& u = u_[c];
    // Periodic faces along c: face n_c repeats face 0, ghost −1 repeats face n_c − 1.
    if (periodic_[c] && active_[c]) {
      std::array<int, 3> lo{0, 0, 0}, hi = n_;
      hi[c] = 1;
      if (c != 2) clip(lo, hi);
      const std::ptrdiff_t s = u.stride(c), top = static_cast<std::ptrdiff_t>(n_[c]) * s;
      serial_box(lo, hi, [&](int i, int j, int k) {
        const std::ptrdiff_t m = u.index(i, j, k);
        u[m + top] = u[m];
        u[m - s] = u[m + top - s];
      });
    }
    // Tangential ghosts along every other active axis a, for all faces 0..n_c along c.
    for (int a = 0; a < 3; ++a) {
      if (a == c || !active_[a]) continue;
      std::array<int, 3> lo{0, 0, 0}, hi = n_;
      hi[c] = n_[c] + 1;
      lo[a] = 0;
      hi[a] = 1;
      const std::ptrdiff_t s = u.stride(a);
      const std::ptrdiff_t last = static_cast<std::ptrdiff_t>(n_[a] - 1) * s;
      // The faces' types and wall velocities as values of their own, so that the loop over the
      // boundary plane keeps them in registers (a store into the field cannot change them).
      const BoundaryType tlo = options_.boundaries[face_index(a, 0)].type;
      const BoundaryType thi = options_.boundaries[face_index(a, 1)].type;
      const double vlo = options_.boundaries[face_index(a, 0)].velocity[c];
      const double vhi = options_.boundaries[face_index(a, 1)].velocity[c];
      const bool two = n_[a] >= 2;
      const bool do_lo = a != 2 || low_end(), do_hi = a != 2 || high_end();
      if (a != 2) clip(lo, hi);
      double* ud = u.data();
      serial_box(lo, hi, [&, tlo, thi, vlo, vhi, two, do_lo, do_hi, s, last, ud](int i, int j, int k) {
        const std::ptrdiff_t m = u.index(i, j, k);  // first cell along a
        const std::ptrdiff_t e = m + last;          // last cell along a
        if (tlo == BoundaryType::kPeriodic) {
          ud[m - s] = ud[e];
          ud[e + s] = ud[m];
          return;
        }
        if (do_lo) {
          if (tlo == BoundaryType::kWall)
            ud[m - s] = two ? (8.0 * vlo - 6.0 * ud[m] + ud[m + s]) / 3.0 : 2.0 * vlo - ud[m];
          else
            ud[m - s] = ud[m];
        }
        if (do_hi) {
          if (thi == BoundaryType::kWall)
            ud[e + s] = two ? (8.0 * vhi - 6.0 * ud[e] + ud[e - s]) / 3.0 : 2.0 * vhi - ud[e];
          else
            ud[e + s] = ud[e];
        }
      });
    }
  }
  halo_velocity();
}

void FluidSolver::halo_velocity() {
  for (int c = 0; c < 3; ++c)
    if (!zero_component_[c]) slabs_->halo(u_[c]);
}

void FluidSolver::fill_pressure_ghosts() {
  for (int a = 0; a < 3; ++a) {
    if (!active_[a]) continue;
    std::array<int, 3> lo{0, 0, 0}, hi = n_;
    hi[a] = 1;
    const std::ptrdiff_t s = p_.stride(a), last = static_cast<std::ptrdiff_t>(n_[a] - 1) * s;
    const BoundaryType tlo = options_.boundaries[face_index(a, 0)].type;
    const BoundaryType thi = options_.boundaries[face_index(a, 1)].type;
    const bool do_lo = a != 2 || low_end(), do_hi = a != 2 || high_end();
    if (a != 2) clip(lo, hi);
    serial_box(lo, hi, [&](int i, int j, int k) {
      const std::ptrdiff_t m = p_.index(i, j, k), e = m + last;
      if (tlo == BoundaryType::kPeriodic) {
        p_[m - s] = p_[e];
        p_[e + s] = p_[m];
        return;
      }
      if (do_lo) p_[m - s] = tlo == BoundaryType::kOutlet ? -p_[m] : p_[m];
      if (do_hi) p_[e + s] = thi == BoundaryType::kOutlet ? -p_[e] : p_[e];
    });
  }
  slabs_->halo(p_);
}

void FluidSolver::build_viscous_lines() {
  for (int c = 0; c < 3; ++c)
    for (int a = 0; a < 3; ++a) {
      auto& rows = line_rows_[c][a];
      rows.clear();
      if (!active_[a]) continue;
      const double s = ih2_[a];
      const int n = n_[a];
      const BoundaryType tlo = options_.boundaries[face_index(a, 0)].type;
      const BoundaryType thi = options_.boundaries[face_index(a, 1)].type;
      if (periodic_[a]) {
        rows.assign(n, {s, -2.0 * s, s});
        continue;
      }
      if (a == c) {
        // Faces 1 … n−1; face 0 and n are walls (δ = 0) or outlets (δ copied from the neighbour).
        for (int i = 1; i < n; ++i) {
          std::array<double, 3> r{s, -2.0 * s, s};
          if (i == 1) {
            r[0] = 0.0;
            if (tlo == BoundaryType::kOutlet) r[1] += s;
          }
          if (i == n - 1) {
            r[2] = 0.0;
            if (thi == BoundaryType::kOutlet) r[1] += s;
          }
          rows.push_back(r);
        }
        continue;
      }
      // Cells 0 … n−1 with the ghost closures of fill_ghosts (homogeneous: δ has fixed walls).
      for (int i = 0; i < n; ++i) {
        std::array<double, 3> r{s, -2.0 * s, s};
        auto close = [&](BoundaryType t, int neighbour) {
          r[neighbour] = 0.0;
          if (t == BoundaryType::kWall && n >= 2) {  // ghost (−6δ₀ + δ₁)/3
            r[1] -= 2.0 * s;
            r[2 - neighbour] += s / 3.0;
          } else if (t == BoundaryType::kWall) {     // ghost −δ₀
            r[1] -= s;
          } else {                                    // slip, outlet: ghost δ₀
            r[1] += s;
          }
        };
        if (i == 0) close(tlo, 0);
        if (i == n - 1) close(thi, 2);
        rows.push_back(r);
      }
    }
}

}  // namespace idem::cfd
