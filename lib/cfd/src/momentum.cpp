// The momentum row kernels of momentum.hpp, specialised per component, active axes and viscous
// treatment.
#include "momentum.hpp"

namespace idem::cfd::detail {

namespace {

// Advective flux difference and Laplacian along a tangential axis A of component C at face m.
// uc, ua: components C and A; sa, sc: the strides of A along A and of C along C.
template <int A>
inline void cross_terms(const double* __restrict uc, const double* __restrict ua, std::ptrdiff_t sa,
                        std::ptrdiff_t sc, double ih, double ih2, std::ptrdiff_t m, double& adv, double& lap) {
  // Edge fluxes (u_C interpolated along A) × (u_A interpolated along C), at the edges above and
  // below the face along A.
  const double fp = (uc[m] + uc[m + sa]) * (ua[m + sa - sc] + ua[m + sa]);
  const double fm = (uc[m - sa] + uc[m]) * (ua[m - sc] + ua[m]);
  adv += 0.25 * (fp - fm) * ih;
  lap += (uc[m + sa] - 2.0 * uc[m] + uc[m - sa]) * ih2;
}

// One row of faces of component C along x (momentum.hpp). A0..A2: which axes are active. The
// first stage (zeta = 0) and the later ones share the code. The kernel's scalars and pointers are
// copied to locals and the pointers marked as not aliasing (next and rprev are fields of their
// own, never one of the velocity components), so that the loop keeps them in registers and
// vectorises; every value is the same expression, evaluated in the same order, as per face.
template <int C, bool A0, bool A1, bool A2, bool IMPLICIT>
void row(const MomentumKernel& K, std::ptrdiff_t m0, int count) {
  constexpr bool act[3] = {A0, A1, A2};
  const double* __restrict uc = K.u[C];
  const double* __restrict u0 = K.u[0];
  const double* __restrict u1 = K.u[1];
  const double* __restrict u2 = K.u[2];
  double* __restrict next = K.next;
  double* __restrict rprev = K.rprev;
  const std::ptrdiff_t s0 = K.s[0], s1 = K.s[1], s2 = K.s[2], sc = K.s[C];
  const double ihx = K.ih[0], ihy = K.ih[1], ihz = K.ih[2], ihc = K.ih[C];
  const double ih2x = K.ih2[0], ih2y = K.ih2[1], ih2z = K.ih2[2], ih2c = K.ih2[C];
  const double nu = K.nu, accel = K.accel, dt = K.dt, gamma = K.gamma, zeta = K.zeta;
  const double alpha_dt = K.alpha * K.dt;
#pragma GCC ivdep
  for (int q = 0; q < count; ++q) {
    const std::ptrdiff_t m = m0 + q;
    double adv = 0.0, lap = 0.0;
    if constexpr (act[C]) {
      const double ur = 0.5 * (uc[m] + uc[m + sc]), ul = 0.5 * (uc[m - sc] + uc[m]);
      adv += (ur * ur - ul * ul) * ihc;
      lap += (uc[m + sc] - 2.0 * uc[m] + uc[m - sc]) * ih2c;
    }
    if constexpr (C != 0 && act[0]) cross_terms<0>(uc, u0, s0, sc, ihx, ih2x, m, adv, lap);
    if constexpr (C != 1 && act[1]) cross_terms<1>(uc, u1, s1, sc, ihy, ih2y, m, adv, lap);
    if constexpr (C != 2 && act[2]) cross_terms<2>(uc, u2, s2, sc, ihz, ih2z, m, adv, lap);
    if constexpr (IMPLICIT) {
      const double n = -adv;
      next[m] = dt * (gamma * n + zeta * rprev[m]) + alpha_dt * (nu * lap + accel);
      rprev[m] = n;
    } else {
      const double r = -adv + nu * lap + accel;
      next[m] = uc[m] + dt * (gamma * r + zeta * rprev[m]);
      rprev[m] = r;
    }
  }
}

template <int C, bool I>
MomentumRow row_for(int mask) {
  switch (mask) {
    case 0: return &row<C, false, false, false, I>;
    case 1: return &row<C, true, false, false, I>;
    case 2: return &row<C, false, true, false, I>;
    case 3: return &row<C, true, true, false, I>;
    case 4: return &row<C, false, false, true, I>;
    case 5: return &row<C, true, false, true, I>;
    case 6: return &row<C, false, true, true, I>;
    default: return &row<C, true, true, true, I>;
  }
}

}  // namespace

MomentumRow momentum_row(int c, int mask, bool implicit) {
  if (implicit) return c == 0 ? row_for<0, true>(mask) : (c == 1 ? row_for<1, true>(mask) : row_for<2, true>(mask));
  return c == 0 ? row_for<0, false>(mask) : (c == 1 ? row_for<1, false>(mask) : row_for<2, false>(mask));
}

}  // namespace idem::cfd::detail
