#include "idem/levelset/field.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace idem::levelset {

SampledField field_of(const Grid& grid) {
  SampledField f;
  f.values = grid.values().data();
  f.dims = grid.dims();
  f.spacing = Eigen::Vector3d::Constant(grid.spacing());
  f.origin = grid.origin();
  return f;
}

SampledField field_of(const Array3<float>& values, const std::array<double, 3>& s, const Eigen::Vector3d& origin) {
  SampledField f;
  f.values = values.data();
  f.dims = {static_cast<int>(values.nx()), static_cast<int>(values.ny()), static_cast<int>(values.nz())};
  f.spacing = Eigen::Vector3d(s[2], s[1], s[0]);
  f.origin = origin;
  return f;
}

namespace {
// Cell index and fraction along one axis, clamped into [0, n-2] x [0, 1] (n >= 2).
inline void locate(double g, int n, int& i, double& t) {
  if (n < 2) {
    i = 0;
    t = 0;
    return;
  }
  if (g <= 0) {
    i = 0;
    t = 0;
  } else if (g >= n - 1) {
    i = n - 2;
    t = 1;
  } else {
    i = std::min(static_cast<int>(g), n - 2);
    t = g - i;
  }
}
inline int clampi(int v, int n) { return v < 0 ? 0 : (v >= n ? n - 1 : v); }
}  // namespace

double trilinear(const SampledField& f, const Eigen::Vector3d& p) {
  const Eigen::Vector3d g = (p - f.origin).cwiseQuotient(f.spacing);
  int i, j, k;
  double tx, ty, tz;
  locate(g.x(), f.dims[0], i, tx);
  locate(g.y(), f.dims[1], j, ty);
  locate(g.z(), f.dims[2], k, tz);
  const int i1 = std::min(i + 1, f.dims[0] - 1), j1 = std::min(j + 1, f.dims[1] - 1), k1 = std::min(k + 1, f.dims[2] - 1);
  const double c00 = f.at(i, j, k) + tx * (f.at(i1, j, k) - f.at(i, j, k));
  const double c10 = f.at(i, j1, k) + tx * (f.at(i1, j1, k) - f.at(i, j1, k));
  const double c01 = f.at(i, j, k1) + tx * (f.at(i1, j, k1) - f.at(i, j, k1));
  const double c11 = f.at(i, j1, k1) + tx * (f.at(i1, j1, k1) - f.at(i, j1, k1));
  const double c0 = c00 + ty * (c10 - c00), c1 = c01 + ty * (c11 - c01);
  double v = c0 + tz * (c1 - c0);
  const Eigen::Vector3d hi = f.origin + Eigen::Vector3d((f.dims[0] - 1) * f.spacing.x(), (f.dims[1] - 1) * f.spacing.y(),
                                                        (f.dims[2] - 1) * f.spacing.z());
  const Eigen::Vector3d q = p.cwiseMax(f.origin).cwiseMin(hi);
  v += (p - q).norm();
  return v;
}

void node_derivatives(const SampledField& f, int i, int j, int k, Eigen::Vector3d& g, Eigen::Matrix3d* H) {
  const int n[3] = {f.dims[0], f.dims[1], f.dims[2]};
  const int c[3] = {i, j, k};
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = clampi(c[a] - 1, n[a]);
    hi[a] = clampi(c[a] + 1, n[a]);
  }
  auto v = [&](int a, int b, int d) { return static_cast<double>(f.at(a, b, d)); };
  const double v0 = v(i, j, k);
  const double xp = v(hi[0], j, k), xm = v(lo[0], j, k);
  const double yp = v(i, hi[1], k), ym = v(i, lo[1], k);
  const double zp = v(i, j, hi[2]), zm = v(i, j, lo[2]);
  const double dx = (hi[0] - lo[0]) * f.spacing.x(), dy = (hi[1] - lo[1]) * f.spacing.y(),
               dz = (hi[2] - lo[2]) * f.spacing.z();
  g = Eigen::Vector3d(dx > 0 ? (xp - xm) / dx : 0, dy > 0 ? (yp - ym) / dy : 0, dz > 0 ? (zp - zm) / dz : 0);
  if (!H) return;
  const double hx = f.spacing.x(), hy = f.spacing.y(), hz = f.spacing.z();
  // Second differences need both neighbours; at the border they are taken as zero.
  const bool okx = hi[0] - lo[0] == 2, oky = hi[1] - lo[1] == 2, okz = hi[2] - lo[2] == 2;
  H->setZero();
  if (okx) (*H)(0, 0) = (xp - 2 * v0 + xm) / (hx * hx);
  if (oky) (*H)(1, 1) = (yp - 2 * v0 + ym) / (hy * hy);
  if (okz) (*H)(2, 2) = (zp - 2 * v0 + zm) / (hz * hz);
  if (okx && oky)
    (*H)(0, 1) = (*H)(1, 0) =
        (v(hi[0], hi[1], k) - v(hi[0], lo[1], k) - v(lo[0], hi[1], k) + v(lo[0], lo[1], k)) / (4 * hx * hy);
  if (okx && okz)
    (*H)(0, 2) = (*H)(2, 0) =
        (v(hi[0], j, hi[2]) - v(hi[0], j, lo[2]) - v(lo[0], j, hi[2]) + v(lo[0], j, lo[2])) / (4 * hx * hz);
  if (oky && okz)
    (*H)(1, 2) = (*H)(2, 1) =
        (v(i, hi[1], hi[2]) - v(i, hi[1], lo[2]) - v(i, lo[1], hi[2]) + v(i, lo[1], lo[2])) / (4 * hy * hz);
}

void derivatives_at(const SampledField& f, const Eigen::Vector3d& p, Eigen::Vector3d& g, Eigen::Matrix3d& H) {
  const Eigen::Vector3d u = (p - f.origin).cwiseQuotient(f.spacing);
  int i, j, k;
  double t[3];
  locate(u.x(), f.dims[0], i, t[0]);
  locate(u.y(), f.dims[1], j, t[1]);
  locate(u.z(), f.dims[2], k, t[2]);
  g.setZero();
  H.setZero();
  for (int c = 0; c < 8; ++c) {
    const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
    const double w = (di ? t[0] : 1 - t[0]) * (dj ? t[1] : 1 - t[1]) * (dk ? t[2] : 1 - t[2]);
    if (w == 0) continue;
    Eigen::Vector3d gc;
    Eigen::Matrix3d Hc;
    node_derivatives(f, std::min(i + di, f.dims[0] - 1), std::min(j + dj, f.dims[1] - 1),
                     std::min(k + dk, f.dims[2] - 1), gc, &Hc);
    g += w * gc;
    H += w * Hc;
  }
}

double curvature_sum(const Eigen::Vector3d& g, const Eigen::Matrix3d& H) {
  const double g2 = g.squaredNorm();
  if (g2 < 1e-24) return 0;
  return (g2 * H.trace() - g.dot(H * g)) / (g2 * std::sqrt(g2));
}

Eigen::Vector2d principal_curvatures(const Eigen::Vector3d& g, const Eigen::Matrix3d& H) {
  const double gn = g.norm();
  if (gn < 1e-12) return Eigen::Vector2d::Zero();
  const Eigen::Vector3d n = g / gn;
  // A tangent basis t1, t2 ⊥ n.
  const Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d t1 = (a - a.dot(n) * n).normalized();
  const Eigen::Vector3d t2 = n.cross(t1);
  const double m11 = t1.dot(H * t1) / gn, m22 = t2.dot(H * t2) / gn, m12 = t1.dot(H * t2) / gn;
  const double mean = 0.5 * (m11 + m22);
  const double disc = std::sqrt(std::max(0.0, 0.25 * (m11 - m22) * (m11 - m22) + m12 * m12));
  return Eigen::Vector2d(mean + disc, mean - disc);
}

}  // namespace idem::levelset
