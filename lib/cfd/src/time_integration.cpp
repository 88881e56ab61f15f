// The time integration of solver.hpp: Wray's three-stage RK3 with a projection after every
// stage, the stage prediction (explicit, or with Crank–Nicolson diffusion in delta form), the
// step-size limits and the diagnosis of an unstable step.
//
// A step of Δt runs, for stages s = 0, 1, 2: fill the ghosts; predict u* (momentum.hpp, and the
// line solves when implicit); set the face values; let the velocity constraint overwrite what it
// prescribes, at the stage's end time t + (α₀ + … + α_s) Δt; project with τ = α_s Δt
// (projection.cpp). The Crank–Nicolson solve (1 − β L_x)(1 − β L_y)(1 − β L_z) δ = RHS,
// β = α_s Δt ν / 2, takes one axis after the other, each a set of independent lines
// (line_solver.hpp); on the slabs the lines along z cross the ranks (SlabComm::solve_z_lines).
#include "idem/cfd/solver.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "grid_loops.hpp"
#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/core/timer.hpp"
#include "line_solver.hpp"
#include "momentum.hpp"
#include "slab_comm.hpp"

namespace idem::cfd {

using detail::nan_max;

namespace {

// Wray's low-storage RK3 (Spalart, Moser & Rogers 1991, appendix A).
constexpr double kGamma[3] = {8.0 / 15.0, 5.0 / 12.0, 3.0 / 4.0};
constexpr double kZeta[3] = {0.0, -17.0 / 60.0, -5.0 / 12.0};
constexpr double kStageEnd[3] = {8.0 / 15.0, 2.0 / 3.0, 1.0};  // fraction of Δt at each stage's end
// RK3's stability bound on the negative real axis (|1 + z + z²/2 + z³/6| ≤ 1 for z ≥ −2.5127),
// and the most negative eigenvalue of the 1D diffusion operator with the quadratic wall closure,
// −4.6188/h² (−4/h² away from walls; computed for n = 16…256, it does not depend on n). Together:
// ν Δt Σ 1/h² ≤ 2.5127/4.6188 = 0.544 with walls (0.628 without).
constexpr double kDiffusionLimit = 2.5127 / 4.6188;
constexpr double kCourantLimitRk3 = 1.7320508075688772;  // √3 on the imaginary axis

}  // namespace

void FluidSolver::predict(int stage, double dt) {
  const int mask = (active_[0] ? 1 : 0) | (active_[1] ? 2 : 0) | (active_[2] ? 4 : 0);
  for (int c = 0; c < 3; ++c) {
    if (zero_component_[c]) continue;
    detail::MomentumKernel K{};
    for (int a = 0; a < 3; ++a) {
      K.u[a] = u_[a].data();
      K.s[a] = u_[a].stride(a);
      K.ih[a] = ih_[a];
      K.ih2[a] = ih2_[a];
    }
    K.next = u_next_[c].data();
    K.rprev = r_prev_[c].data();
    K.nu = options_.kinematic_viscosity;
    K.accel = accel_[c];
    K.dt = dt;
    K.gamma = kGamma[stage];
    K.zeta = kZeta[stage];
    K.alpha = kGamma[stage] + kZeta[stage];
    const detail::MomentumRow row = detail::momentum_row(c, mask, implicit_);
    // Faces updated by the momentum equation: all but wall and outlet faces along c.
    std::array<int, 3> lo{0, 0, 0}, hi = n_;
    if (!periodic_[c]) lo[c] = 1;
    clip(lo, hi);
    if (hi[0] <= lo[0] || hi[1] <= lo[1] || hi[2] <= lo[2]) continue;
    // At stage 0, ζ = 0 multiplies r_prev_, which is always finite (zero at first; a step
    // that makes it non-finite ends the run), so it needs no clearing.
    const Field& u = u_[c];
    detail::parallel_rows(lo, hi, [&](int i, int j, int k) { return u.index(i, j, k); },
                          [&](std::ptrdiff_t m0, int count) { row(K, m0, count); });
    if (implicit_) solve_viscous(c, 0.5 * K.alpha * dt * options_.kinematic_viscosity);
  }
  for (int c = 0; c < 3; ++c)
    if (!zero_component_[c]) u_[c].swap(u_next_[c]);
  umax_valid_ = false;
}

// Solves for δ in u_next_[c] and ends with u_next_[c] = u* = u + δ: on the last axis solved,
// when its lines run neighbours along x (solve_lines), each value is added as its back
// substitution ends; otherwise in a pass of its own.
void FluidSolver::solve_viscous(int c, double beta) {
  Field& d = u_next_[c];
  const Field& u = u_[c];
  std::array<int, 3> lo{0, 0, 0}, hi = n_;
  if (!periodic_[c]) lo[c] = 1;
  const std::array<int, 3> whole_lo = lo, whole_hi = hi;  // the lines along z start at whole_lo[2]
  clip(lo, hi);
  int last = -1;
  for (int a = 0; a < 3; ++a)
    if (active_[a] && !line_rows_[c][a].empty()) last = a;
  bool added = false;
  for (int a = 0; a < 3; ++a) {
    if (!active_[a] || line_rows_[c][a].empty()) continue;
    const detail::LineFactors f = detail::factor_line(line_rows_[c][a], periodic_[a], beta);
    const std::ptrdiff_t s = d.stride(a);
    const Timer z_timer;
    if (a == 2 && distributed()) {
      std::array<int, 3> zlo = lo, zhi = hi;
      zlo[2] = whole_lo[2];
      zhi[2] = whole_hi[2];
      slabs_->solve_z_lines(f, d, zlo, zhi);
      times_.z_lines += z_timer.seconds();
    } else if (a == 0) {
      // Lines along x, in blocks of up to kLineBlock (solve_line_block).
      constexpr int kBlock = detail::kLineBlock;
      std::vector<std::ptrdiff_t> offsets;
      for (int k = lo[2]; k < hi[2]; ++k)
        for (int j = lo[1]; j < hi[1]; ++j) offsets.push_back(d.index(lo[0], j, k));
      const int blocks = static_cast<int>((offsets.size() + kBlock - 1) / kBlock);
      tbb::parallel_for(0, blocks, [&](int bl) {
        const int first = kBlock * bl, count = std::min<int>(kBlock, static_cast<int>(offsets.size()) - first);
        detail::solve_line_block(f, d.data(), offsets.data() + first, count);
      });
    } else {
      const int width = hi[0] - lo[0];
      const int b = 3 - a;  // the other non-x axis: lines along a at every (x, b)
      const bool add = a == last;
      tbb::parallel_for(lo[b], hi[b], [&](int q) {
        std::array<int, 3> idx{lo[0], 0, 0};
        idx[a] = lo[a];
        idx[b] = q;
        const std::ptrdiff_t m = d.index(idx[0], idx[1], idx[2]);
        detail::solve_lines(f, d.data() + m, s, width, add ? u.data() + m : nullptr);
      });
      added = add;
      if (a == 2) times_.z_lines += z_timer.seconds();
    }
  }
  if (added) return;
  // u* = u + δ
  double* next = d.data();
  const double* cur = u.data();
  detail::parallel_rows(lo, hi, [&](int i, int j, int k) { return u.index(i, j, k); },
                        [&](std::ptrdiff_t m0, int count) {
#pragma GCC ivdep
                          for (int i = 0; i < count; ++i) next[m0 + i] += cur[m0 + i];
                        });
}

double FluidSolver::courant_number(double dt) const {
  const auto m = max_abs_velocity();
  double c = 0;
  for (int a = 0; a < 3; ++a)
    if (active_[a]) c += m[a] * ih_[a];
  return c * dt;
}

double FluidSolver::diffusion_number(double dt) const {
  double s = 0;
  for (int a = 0; a < 3; ++a)
    if (active_[a]) s += ih2_[a];
  return options_.kinematic_viscosity * dt * s;
}

double FluidSolver::stable_time_step() const {
  const double per_second = courant_number(1.0);
  const double adv = per_second > 0 ? options_.cfl / per_second : std::numeric_limits<double>::infinity();
  const double dn = diffusion_number(1.0);
  const double cap = implicit_ ? options_.implicit_diffusion_number : options_.diffusion_number;
  const double visc = dn > 0 ? cap / dn : std::numeric_limits<double>::infinity();
  return std::min(adv, visc);
}

void FluidSolver::fail_unstable(const std::string& what, double dt, double umax) const {
  const double dn = diffusion_number(dt);
  // The Courant number from the per-component maxima when they are finite; else from the last
  // finite state is unknown, and only the viscous part can be judged.
  const auto m = max_abs_velocity();
  double per_second = 0;
  bool finite = true;
  for (int a = 0; a < 3; ++a)
    if (active_[a]) {
      finite = finite && std::isfinite(m[a]);
      per_second += (std::isfinite(m[a]) ? m[a] : 0.0) * ih_[a];
    }
  const double courant = per_second * dt;
  const double visc_limit = kDiffusionLimit / diffusion_number(1.0);
  std::vector<std::string> causes;
  if (!implicit_ && dn > kDiffusionLimit)
    causes.push_back(cat("the time step is above the viscous stability limit (diffusion number ν·Δt·Σ1/h² ≤ ",
                         kDiffusionLimit, ", i.e. Δt ≤ ", visc_limit, " s on this grid)"));
  if (courant > kCourantLimitRk3)
    causes.push_back(cat("the time step is above the advective stability limit (Courant number ≤ √3",
                         per_second > 0 ? cat(", i.e. Δt ≤ ", kCourantLimitRk3 / per_second, " s at this velocity")
                                        : std::string(),
                         ")"));
  if (causes.empty())
    causes.push_back(finite ? "the flow ran away within a stable step: a wall velocity or body force far beyond what "
                              "the grid resolves?"
                            : "an unstable time step in an earlier step (Courant or diffusion number above the limit)");
  throw NumericalError(cat("fluid: ", what, " at step ", steps_, " (t = ", time_, " s) with Δt = ", dt,
                           " s: max|u| = ", umax, " m/s, Courant number ", finite ? cat(courant) : std::string("not finite"),
                           ", diffusion number ", dn, ". Likely cause: ", join(causes, "; and "),
                           ". Use simulate.time_step: auto (cfl ", options_.cfl, ", diffusion_number ",
                           options_.diffusion_number, ") or a smaller fixed step"));
}

StepInfo FluidSolver::step(double dt) {
  const Timer step_timer;
  struct AddOnExit {  // step() as a whole, however it leaves
    const Timer& t;
    double& total;
    ~AddOnExit() { total += t.seconds(); }
  } add_on_exit{step_timer, times_.step};
  if (!(dt > 0) || !std::isfinite(dt)) throw NumericalError(cat("fluid: time step ", dt, " s at step ", steps_, " is not positive"));
  StepInfo info;
  info.dt = dt;
  const double umax = max_velocity();
  info.courant = courant_number(dt);
  info.diffusion_number = diffusion_number(dt);
  if (!std::isfinite(umax)) fail_unstable("the velocity is not finite", dt, umax);
  if (info.courant > options_.courant_limit)
    fail_unstable(cat("the Courant number exceeds courant_limit ", options_.courant_limit), dt, umax);
  if (track_change_)
    for (int c = 0; c < 3; ++c) u_old_[c] = u_[c];

  for (int stage = 0; stage < 3; ++stage) {
    fill_ghosts();
    predict(stage, dt);
    apply_face_bcs();
    if (constraint_) constraint_(*this, time_ + kStageEnd[stage] * dt);
    const double alpha = kGamma[stage] + kZeta[stage];
    project_with(alpha * dt);
    umax_valid_ = false;
  }
  fill_ghosts();
  time_ += dt;
  ++steps_;
  info.max_velocity = max_velocity();
  if (!std::isfinite(info.max_velocity)) fail_unstable("the velocity became non-finite", dt, info.max_velocity);

  if (track_change_) {
    double change = 0;
    for (int c = 0; c < 3; ++c) {
      std::array<int, 3> lo{0, 0, 0}, hi = n_;
      hi[c] = n_[c] + 1;
      clip(lo, hi);
      std::vector<double> plane(hi[2], 0.0);
      const Field& a = u_[c];
      const Field& b = u_old_[c];
      tbb::parallel_for(lo[2], hi[2], [&](int k) {
        double m = 0;
        for (int j = 0; j < hi[1]; ++j)
          for (int i = 0; i < hi[0]; ++i) {
            const std::ptrdiff_t q = a.index(i, j, k);
            m = nan_max(m, std::fabs(a[q] - b[q]));
          }
        plane[k] = m;
      });
      for (double v : plane) change = nan_max(change, v);
    }
    slabs_->reduce_max(&change, 1);
    info.change_rate = change / dt;
  }
  return info;
}

}  // namespace idem::cfd
