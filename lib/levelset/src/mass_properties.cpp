#include "idem/levelset/mass_properties.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::levelset {

namespace {
constexpr double kPi = 3.14159265358979323846;

// Accumulates raw moments of a weight about a reference point.
struct Moments {
  double m0 = 0;
  Eigen::Vector3d m1 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d m2 = Eigen::Matrix3d::Zero();
  double area = 0;
};

// The band correction needs ∇φ and the curvature sum at a node; κ is clamped to ±2/h (a radius of
// curvature below half a grid spacing is not resolved and would only amplify noise).
template <bool kFull>
Moments integrate(const SampledField& f, double eps, bool second_order, double shift) {
  Moments m;
  const double t2half = 0.5 * delta_second_moment(eps);
  const double kmax = 2.0 / f.min_spacing();
  const Eigen::Vector3d ref = f.node(f.dims[0] / 2, f.dims[1] / 2, f.dims[2] / 2);
  for (int k = 0; k < f.dims[2]; ++k)
    for (int j = 0; j < f.dims[1]; ++j) {
      const float* row = f.values + f.index(0, j, k);
      for (int i = 0; i < f.dims[0]; ++i) {
        const double phi = row[i] + shift;
        if (phi >= eps) continue;
        const Eigen::Vector3d r = f.node(i, j, k) - ref;
        if (phi <= -eps) {
          m.m0 += 1;
          if (kFull) {
            m.m1 += r;
            m.m2.noalias() += r * r.transpose();
          }
          continue;
        }
        const double w = heaviside(-phi, eps);
        m.m0 += w;
        if (kFull) {
          m.m1 += w * r;
          m.m2.noalias() += w * (r * r.transpose());
        }
        if (!second_order && !kFull) continue;
        Eigen::Vector3d g;
        Eigen::Matrix3d H;
        node_derivatives(f, i, j, k, g, &H);
        const double gn = g.norm();
        if (gn < 1e-12) continue;
        const double da = smoothed_delta(phi, eps) * gn;  // surface element per volume element
        m.area += da;
        if (!second_order) continue;
        const Eigen::Vector3d n = g / gn;
        const double kappa = std::clamp(curvature_sum(g, H), -kmax, kmax);
        const double c = t2half * da;
        m.m0 -= c * kappa;
        if (kFull) {
          m.m1 -= c * (n + kappa * r);
          m.m2.noalias() -= c * (n * r.transpose() + r * n.transpose() + kappa * (r * r.transpose()));
        }
      }
    }
  const double dv = f.spacing.prod();
  m.m0 *= dv;
  m.m1 = m.m1 * dv + m.m0 * ref;  // first moment about the origin of the frame
  m.m2 *= dv;                     // second moment about ref
  m.area *= dv;
  (void)ref;
  return m;
}
}  // namespace

double heaviside(double x, double eps) {
  if (x <= -eps) return 0;
  if (x >= eps) return 1;
  return 0.5 * (1 + x / eps + std::sin(kPi * x / eps) / kPi);
}

double smoothed_delta(double x, double eps) {
  if (x <= -eps || x >= eps) return 0;
  return (1 + std::cos(kPi * x / eps)) / (2 * eps);
}

double delta_second_moment(double eps) { return eps * eps * (1.0 / 3.0 - 2.0 / (kPi * kPi)); }

MassProperties mass_properties(const SampledField& f, double eps, bool second_order, double shift) {
  if (!(eps > 0)) throw ConfigError(cat("Heaviside half-width must be > 0, got ", eps));
  const Moments m = integrate<true>(f, eps, second_order, shift);
  MassProperties p;
  p.volume = m.m0;
  p.interface_area = m.area;
  if (!(m.m0 > 0)) return p;
  const Eigen::Vector3d ref = f.node(f.dims[0] / 2, f.dims[1] / 2, f.dims[2] / 2);
  p.centroid = m.m1 / m.m0;
  // Second moment about the centroid: S_c = S_ref − V d dᵀ with d = c − ref.
  const Eigen::Vector3d d = p.centroid - ref;
  const Eigen::Matrix3d S = m.m2 - m.m0 * d * d.transpose();
  p.inertia = S.trace() * Eigen::Matrix3d::Identity() - S;
  p.inertia = 0.5 * (p.inertia + p.inertia.transpose());
  return p;
}

double level_set_volume(const SampledField& f, double eps, bool second_order, double shift) {
  return integrate<false>(f, eps, second_order, shift).m0;
}

double volume_preserving_shift(const SampledField& f, double eps, double target, double max_shift,
                               bool second_order) {
  if (!(target > 0)) throw NumericalError(cat("volume-preserving shift: target volume ", target, " is not positive"));
  auto vol = [&](double c) { return level_set_volume(f, eps, second_order, c); };
  // V(c) decreases with c. Bracket the root in [lo, hi] with V(lo) >= target >= V(hi).
  double lo = 0, hi = 0, vlo = vol(0), vhi = vlo;
  const double step = 0.25 * f.min_spacing();
  if (vlo >= target) {
    while (vhi > target) {
      hi += step;
      if (hi > max_shift) throw NumericalError(cat("volume-preserving shift: no shift up to +", max_shift,
                                                   " m reduces the volume ", vlo, " to ", target));
      vhi = vol(hi);
    }
  } else {
    while (vlo < target) {
      lo -= step;
      if (-lo > max_shift) throw NumericalError(cat("volume-preserving shift: no shift down to -", max_shift,
                                                    " m raises the volume ", vhi, " to ", target));
      vlo = vol(lo);
    }
  }
  // Secant steps kept inside the bracket (regula falsi, Illinois variant).
  double c = hi;
  int side = 0;
  for (int it = 0; it < 60; ++it) {
    if (vlo == vhi) break;
    c = (lo * (vhi - target) - hi * (vlo - target)) / (vhi - vlo);
    const double v = vol(c);
    if (std::abs(v - target) <= 1e-10 * target) break;
    if (v > target) {
      lo = c;
      vlo = v;
      if (side == -1) vhi = target + 0.5 * (vhi - target);
      side = -1;
    } else {
      hi = c;
      vhi = v;
      if (side == 1) vlo = target + 0.5 * (vlo - target);
      side = 1;
    }
    if (hi - lo < 1e-9 * f.min_spacing()) break;
  }
  return c;
}

PrincipalFrame principal_frame(const Eigen::Matrix3d& inertia) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (inertia + inertia.transpose()));
  PrincipalFrame f;
  f.moments = es.eigenvalues();  // ascending
  Eigen::Matrix3d R = es.eigenvectors();
  for (int c = 0; c < 2; ++c) {
    Eigen::Index at;
    R.col(c).cwiseAbs().maxCoeff(&at);
    if (R(at, c) < 0) R.col(c) = -R.col(c);
  }
  R.col(2) = R.col(0).cross(R.col(1)).normalized();
  f.rotation = R;
  return f;
}

Eigen::Vector3d equivalent_ellipsoid(const Eigen::Vector3d& I, double volume) {
  if (!(volume > 0)) return Eigen::Vector3d::Zero();
  const double k = 5.0 / (2.0 * volume);
  const double a2 = k * (I[1] + I[2] - I[0]), b2 = k * (I[0] + I[2] - I[1]), c2 = k * (I[0] + I[1] - I[2]);
  Eigen::Vector3d r(std::sqrt(std::max(a2, 0.0)), std::sqrt(std::max(b2, 0.0)), std::sqrt(std::max(c2, 0.0)));
  std::sort(r.data(), r.data() + 3, std::greater<double>());
  return r;
}

}  // namespace idem::levelset
