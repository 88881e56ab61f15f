// The momentum row kernels of momentum.hpp, specialised per component, active axes and viscous
// treatment.
#include "momentum.hpp"

namespace idem::cfd::detail {

namespace {

// Advective flux difference and Laplacian along a tangential axis A of component C.
template <int C, int A>
inline void cross_terms(const MomentumKernel& K, std::ptrdiff_t m, const double* uc, double& adv, double& lap) {
  const double* ua = K.u[A];
  const std::ptrdiff_t sa = K.s[A], sc = K.s[C];
  // Edge fluxes (u_C interpolated along A) × (u_A interpolated along C), at the edges above and
  // below the face along A.
  const double fp = (uc[m] + uc[m + sa]) * (ua[m + sa - sc] + ua[m + sa]);
  const double fm = (uc[m - sa] + uc[m]) * (ua[m - sc] + ua[m]);
  adv += 0.25 * (fp - fm) * K.ih[A];
  lap += (uc[m + sa] - 2.0 * uc[m] + uc[m - sa]) * K.ih2[A];
}

// One row of faces of component C along x (momentum.hpp). A0..A2: which axes are active. The
// first stage (zeta = 0) and the later ones share the code.
template <int C, bool A0, bool A1, bool A2, bool IMPLICIT>
void row(const MomentumKernel& K, std::ptrdiff_t m0, int count) {
  constexpr bool act[3] = {A0, A1, A2};
  const double* uc = K.u[C];
  double* next = K.next;
  double* rprev = K.rprev;
  for (int q = 0; q < count; ++q) {
    const std::ptrdiff_t m = m0 + q;
    double adv = 0.0, lap = 0.0;
    if constexpr (act[C]) {
      const std::ptrdiff_t s = K.s[C];
      const double ur = 0.5 * (uc[m] + uc[m + s]), ul = 0.5 * (uc[m - s] + uc[m]);
      adv += (ur * ur - ul * ul) * K.ih[C];
      lap += (uc[m + s] - 2.0 * uc[m] + uc[m - s]) * K.ih2[C];
    }
    if constexpr (C != 0 && act[0]) cross_terms<C, 0>(K, m, uc, adv, lap);
    if constexpr (C != 1 && act[1]) cross_terms<C, 1>(K, m, uc, adv, lap);
    if constexpr (C != 2 && act[2]) cross_terms<C, 2>(K, m, uc, adv, lap);
    if constexpr (IMPLICIT) {
      const double n = -adv;
      next[m] = K.dt * (K.gamma * n + K.zeta * rprev[m]) + K.alpha * K.dt * (K.nu * lap + K.accel);
      rprev[m] = n;
    } else {
      const double r = -adv + K.nu * lap + K.accel;
      next[m] = uc[m] + K.dt * (K.gamma * r + K.zeta * rprev[m]);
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
