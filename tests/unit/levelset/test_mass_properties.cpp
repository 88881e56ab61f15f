// Mass properties from the smoothed Heaviside against closed forms: a solid ellipsoid with
// semi-axes a, b, c has V = 4/3 π abc and I_x = m (b² + c²)/5 (cyclic); a sphere of radius r,
// I = 2/5 m r².
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "idem/levelset/field.hpp"
#include "idem/levelset/grain_shape.hpp"
#include "idem/levelset/mass_properties.hpp"

using namespace idem;
using namespace idem::levelset;

namespace {
constexpr double kPi = 3.14159265358979323846;

struct Errors {
  double volume, inertia;  // relative, worst principal moment for the inertia
};

// Relative errors of an ellipsoid (semi-axes in voxels of 0.1 mm) rasterised as a CT scan would
// see it (a voxel is inside when its centre is; the centre off the voxel lattice by a fixed,
// arbitrary fraction, so no symmetry flatters the raster) and run through build_shape.
Errors ellipsoid_errors(const Eigen::Vector3d& semi_axes_voxels) {
  const double h = 1e-4;
  const Eigen::Vector3d e = semi_axes_voxels * h;
  const Array3<std::uint8_t> mask =
      rasterize_ellipsoid(e, Eigen::Matrix3d::Identity(), h, Eigen::Vector3d(0.23, -0.41, 0.12) * h);
  const GrainShape s = build_shape(mask, {h, h, h});
  const double v = 4.0 / 3.0 * kPi * e.prod();
  // Sorted semi-axes a >= b >= c go with ascending moments.
  Eigen::Vector3d a = e;
  std::sort(a.data(), a.data() + 3, std::greater<double>());
  const Eigen::Vector3d I(v * (a[1] * a[1] + a[2] * a[2]) / 5, v * (a[0] * a[0] + a[2] * a[2]) / 5,
                          v * (a[0] * a[0] + a[1] * a[1]) / 5);
  Errors err{s.volume / v - 1, 0};
  for (int k = 0; k < 3; ++k) err.inertia = std::max(err.inertia, std::abs(s.principal_inertia[k] / I[k] - 1));
  return err;
}
}  // namespace

TEST(Heaviside, IsTheStandardSmoothedStepAndItsDerivative) {
  // Kawamoto et al. 2016: H = ½(1 + x/ε + sin(πx/ε)/π) on |x| ≤ ε; δ = H' integrates to 1 and
  // has second moment ε²(1/3 − 2/π²).
  const double eps = 1.5;
  EXPECT_EQ(heaviside(-2, eps), 0);
  EXPECT_EQ(heaviside(2, eps), 1);
  EXPECT_DOUBLE_EQ(heaviside(0, eps), 0.5);
  double sum = 0, m2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = -eps + 2 * eps * (i + 0.5) / n;
    sum += smoothed_delta(x, eps) * 2 * eps / n;
    m2 += x * x * smoothed_delta(x, eps) * 2 * eps / n;
    EXPECT_NEAR((heaviside(x + 1e-6, eps) - heaviside(x - 1e-6, eps)) / 2e-6, smoothed_delta(x, eps), 1e-5);
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
  EXPECT_NEAR(m2, delta_second_moment(eps), 1e-9);
}

TEST(MassProperties, SphereAtTwentyVoxelsPerRadiusMatchesClosedForm) {
  // 20 voxels per radius: the accuracy asked of the level set is 0.5 % on V and I.
  const Errors e = ellipsoid_errors(Eigen::Vector3d(20, 20, 20));
  std::printf("sphere 20 vox: dV %.4f%%  dI(max) %.4f%%\n", 100 * e.volume, 100 * e.inertia);
  EXPECT_LT(std::abs(e.volume), 0.005);
  EXPECT_LT(e.inertia, 0.005);
}

TEST(MassProperties, SpherePrimitiveHasTheExactVolumeAndItsInertia) {
  // make_sphere encloses the sphere's exact volume (not its raster's); the inertia is then the
  // level set's own, within 0.5 % at 20 voxels per radius. The body origin is the centre of
  // mass and the body axes are principal.
  const double r = 1e-3;
  const GrainShape s = make_sphere(r, 40);
  const double v = 4.0 / 3.0 * kPi * r * r * r, i = 0.4 * v * r * r;
  std::printf("make_sphere 20 vox: dV %.2e  dI %.4f %.4f %.4f %%\n", s.volume / v - 1,
              100 * (s.principal_inertia[0] / i - 1), 100 * (s.principal_inertia[1] / i - 1),
              100 * (s.principal_inertia[2] / i - 1));
  EXPECT_NEAR(s.volume / v, 1.0, 1e-6);  // the shift is solved to 1e-10; float storage of phi
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.principal_inertia[k] / i, 1.0, 0.005) << k;
  EXPECT_LT(s.residual_product_of_inertia, 1e-4);
  EXPECT_LT(s.centroid.norm(), 1e-3 * r);
  EXPECT_NEAR(s.equivalent_diameter / (2 * r), 1.0, 1e-6);
}

TEST(MassProperties, EllipsoidAtTwentyVoxelsPerRadiusMatchesClosedForm) {
  // Semi-axes 45, 30, 20 voxels: at least 20 voxels along every radius.
  const Errors e = ellipsoid_errors(Eigen::Vector3d(45, 30, 20));
  std::printf("ellipsoid 45:30:20 vox: dV %.4f%%  dI(max) %.4f%%\n", 100 * e.volume, 100 * e.inertia);
  EXPECT_LT(std::abs(e.volume), 0.005);
  EXPECT_LT(e.inertia, 0.005);
}

TEST(MassProperties, ErrorsShrinkWithResolution) {
  // At 5, 10 and 20 voxels per (shortest) radius the errors of V and I fall with the resolution
  // (the Heaviside smearing, the smoothing and the raster are all O((h/R)²)).
  Errors prev{1, 1};
  for (double vpr : {5.0, 10.0, 20.0}) {
    const Errors sp = ellipsoid_errors(Eigen::Vector3d(vpr, vpr, vpr));
    const Errors el = ellipsoid_errors(Eigen::Vector3d(2.25, 1.5, 1.0) * vpr);
    std::printf("%4.0f voxels/radius: sphere dV %+.4f%% dI %.4f%% | ellipsoid dV %+.4f%% dI %.4f%%\n", vpr,
                100 * sp.volume, 100 * sp.inertia, 100 * el.volume, 100 * el.inertia);
    const double worst = std::max({std::abs(sp.volume), sp.inertia, std::abs(el.volume), el.inertia});
    const double worst_prev = std::max(prev.volume, prev.inertia);
    EXPECT_LT(worst, worst_prev) << vpr;
    prev = {worst, worst};
  }
}

TEST(MassProperties, RotatedEllipsoidComesBackInItsPrincipalFrame) {
  // An ellipsoid 24:16:10 voxels turned by an arbitrary rotation in the voxel grid: the body axes
  // come back sorted a ≥ b ≥ c along body x, y, z, and body x, y, z are the rotated long,
  // middle and short axes (up to sign).
  const Eigen::Matrix3d Q = (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
                             Eigen::AngleAxisd(-1.1, Eigen::Vector3d(-0.3, 1, 0.2).normalized()))
                                .toRotationMatrix();
  const double h = 1e-4;
  const Eigen::Vector3d e(24, 16, 10);
  const Array3<std::uint8_t> mask = rasterize_ellipsoid(e * h, Q, h, Eigen::Vector3d(0.31, -0.17, 0.05) * h);
  const GrainShape s = build_shape(mask, {h, h, h});
  EXPECT_GE(s.axes[0], s.axes[1]);
  EXPECT_GE(s.axes[1], s.axes[2]);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.axes[k] / (e[k] * h), 1.0, 0.01) << k;
  const Eigen::Matrix3d R = s.orientation.toRotationMatrix();
  for (int k = 0; k < 3; ++k) {
    const double c = std::abs(R.col(k).dot(Q.col(k)));
    std::printf("axis %d: |cos| = %.6f\n", k, c);
    EXPECT_GT(c, std::cos(0.5 * kPi / 180)) << "body axis " << k << " is off by more than 0.5 degrees";
  }
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  // The stored level set is in its principal frame: its own products of inertia, integrated on
  // the body grid, vanish to the quadrature's accuracy (the frame came from the voxel grid).
  std::printf("products of inertia on the body grid: %.2e of the trace\n", s.residual_product_of_inertia);
  EXPECT_LT(s.residual_product_of_inertia, 1e-4);
  EXPECT_LT(s.principal_inertia[0], s.principal_inertia[1]);
  EXPECT_LT(s.principal_inertia[1], s.principal_inertia[2]);
}

TEST(MassProperties, AnisotropicVoxelsGiveTheSameGrain) {
  // The same sphere on voxels twice as long along z: the EDT and the smoothing work in metres,
  // so volume and inertia agree with the closed form to within the coarser axis' accuracy.
  const double r = 1e-3, h = r / 16;
  const std::array<double, 3> s{2 * h, h, h};
  const int nz = 24, ny = 44, nx = 44;
  Array3<std::uint8_t> mask(nz, ny, nx, 0);
  const Eigen::Vector3d c(nx * h / 2 + 0.23 * h, ny * h / 2 - 0.41 * h, nz * 2 * h / 2 + 0.12 * h);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        mask(z, y, x) = (Eigen::Vector3d((x + 0.5) * h, (y + 0.5) * h, (z + 0.5) * 2 * h) - c).norm() < r;
  const GrainShape g = build_shape(mask, s);
  const double v = 4.0 / 3.0 * kPi * r * r * r, i = 0.4 * v * r * r;
  std::printf("anisotropic sphere: dV %.4f%% dI %.4f %.4f %.4f%%, centroid off %.3g voxels\n", 100 * (g.volume / v - 1),
              100 * (g.principal_inertia[0] / i - 1), 100 * (g.principal_inertia[1] / i - 1),
              100 * (g.principal_inertia[2] / i - 1), (g.centroid - c).norm() / h);
  EXPECT_NEAR(g.volume / v, 1.0, 0.01);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(g.principal_inertia[k] / i, 1.0, 0.02);
  EXPECT_LT((g.centroid - c).norm(), 0.05 * h);
  EXPECT_NEAR(g.phi.spacing(), h, 1e-15);  // body grid at the smallest voxel edge
}

TEST(LevelSet, SpherePrimitiveIsASignedDistance) {
  // The DEM reads φ as a depth (force −kφ∇φ), so φ must be a signed distance: |∇φ| = 1 and
  // φ(x) = |x| − R below the surface. Without re-distancing, the EDT's half-voxel convention
  // gives |∇φ| ≈ 0.90 at an oblique surface and a depth error of ~0.25 voxel at 0.2 R
  // (redistance.hpp). At 20 voxels per diameter the trilinear gradient of a sampled distance
  // still varies within a cell, by O(h/R) pointwise, but its mean over the surface is within 2 %
  // of 1 (measured 0.997), and the depth at 0.2 R is within 0.1 voxel (measured 0.03).
  const double R = 0.425e-3, vpd = 20, h = 2 * R / vpd;
  const GrainShape s = make_sphere(R, vpd);
  std::uint64_t state = 12345;
  auto uniform = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  double grad_sum = 0, depth_err = 0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const double z = 2 * uniform() - 1, a = 2 * kPi * uniform(), r = std::sqrt(1 - z * z);
    const Eigen::Vector3d u(r * std::cos(a), r * std::sin(a), z);
    Eigen::Vector3d grad;
    s.phi.value_and_gradient(R * u, grad);
    grad_sum += grad.norm();
    depth_err += std::abs(s.phi.value(0.8 * R * u) - (-0.2 * R));
  }
  std::printf("make_sphere 20 vpd: mean |grad phi| %.4f, mean depth error at 0.2 R %.3f voxel\n", grad_sum / n,
              depth_err / n / h);
  EXPECT_NEAR(grad_sum / n, 1.0, 0.02);
  EXPECT_LT(depth_err / n, 0.1 * h);
}
