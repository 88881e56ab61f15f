// Internal to lib/cfd: the momentum kernels of the RK3 stages (solver.hpp).
//
// One kernel call updates a row of faces of one velocity component C, contiguous along x, from
// the current velocity: the advective flux difference in conservative form with central
// interpolation (∂(u_C u_C)/∂x_C from the face averages at the cell centres, ∂(u_C u_A)/∂x_A from
// the edge products of u_C averaged along A and u_A averaged along C) and the 7-point Laplacian,
// over the active axes only. With R = −∇·(u u_C) + ν Δu_C + a_C (explicit) or N = −∇·(u u_C)
// (implicit), stage s of Wray's RK3 writes
//
//   explicit  next = u + Δt (γ_s R + ζ_s R_prev),                    R_prev ← R
//   implicit  next = δ = Δt (γ_s N + ζ_s N_prev) + α_s Δt (ν Δu + a), N_prev ← N
//
// and FluidSolver::solve_viscous then solves (I − ½ α_s Δt ν Δ) δ = next (Crank–Nicolson).
// The kernel reads the faces one step away along every active axis (the ghosts filled before the
// stage) and writes only `next` and `rprev` at the row's own faces; `next` and `rprev` must be
// arrays of their own, overlapping neither each other nor any velocity component (the row loop is
// compiled on that assumption, so that it vectorises).
#pragma once

#include <cstddef>

namespace idem::cfd::detail {

// Everything a momentum row needs, flattened for the inner loop.
struct MomentumKernel {
  const double* u[3];            // the three components' data (padded layout, grid.hpp)
  double* next;                  // component C's result
  double* rprev;                 // component C's R (explicit) or N (implicit) of the last stage
  std::ptrdiff_t s[3];           // stride of component a along axis a
  double ih[3], ih2[3];          // 1/h_a, 1/h_a²
  double nu, accel, dt, gamma, zeta, alpha;  // ν, a_C, Δt and the stage's γ, ζ, α = γ + ζ
};

// Updates `count` faces from linear index m0 on (x fastest).
using MomentumRow = void (*)(const MomentumKernel& kernel, std::ptrdiff_t m0, int count);

// The row kernel of component c (0, 1, 2) for the active axes in `active_mask` (bit a set when
// axis a is active) and the viscous treatment: one specialisation per case, so the inner loop
// holds no branches and skips the inactive axes' terms.
MomentumRow momentum_row(int c, int active_mask, bool implicit);

}  // namespace idem::cfd::detail
