// Shape metrics against closed forms: a sphere has Wadell sphericity 1 and roundness 1; an
// ellipsoid a:b:c has Krumbein sphericity (bc/a²)^(1/3).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "idem/levelset/grain_shape.hpp"
#include "idem/levelset/morphology.hpp"

using namespace idem;
using namespace idem::levelset;

TEST(Morphology, KrumbeinSphericityOfAnEllipsoid) {
  // 24:16:10 voxels: (16·10/24²)^(1/3) = 0.6527; the equivalent ellipsoid comes from the
  // inertia, which is within a fraction of a percent, so within 2 %.
  const double h = 1e-4;
  const Array3<std::uint8_t> mask =
      rasterize_ellipsoid(Eigen::Vector3d(24, 16, 10) * h, Eigen::Matrix3d::Identity(), h,
                          Eigen::Vector3d(0.23, -0.41, 0.12) * h);
  const GrainShape s = build_shape(mask, {h, h, h});
  const double expected = std::cbrt(16.0 * 10.0 / (24.0 * 24.0));
  std::printf("Krumbein %.4f (exact %.4f), axes %.3f %.3f %.3f voxels\n", s.morphology.sphericity_krumbein, expected,
              s.axes[0] / h, s.axes[1] / h, s.axes[2] / h);
  EXPECT_NEAR(s.morphology.sphericity_krumbein / expected, 1.0, 0.02);
  EXPECT_NEAR(krumbein_sphericity(Eigen::Vector3d(24, 16, 10)), expected, 1e-15);
}

TEST(Morphology, SphereIsSphericalAndRound) {
  // Wadell: area from marching tetrahedra on the smoothed φ; a sphere at 20 voxels per radius
  // is within 2 % of 1. Roundness: no part of a sphere is curved tighter than its inscribed
  // sphere, so 1 but for the voxel staircase, which leaves curvature noise that biases κ1 (the
  // larger of two noisy eigenvalues) up by ~1 % at the curvature scale (0.25 r_in = 5 voxels).
  const GrainShape s = make_sphere(1e-3, 40);
  const double h = s.phi.spacing();
  std::printf("sphere: Wadell %.4f, Krumbein %.4f, roundness %.4f (%d corners), r_in %.3f voxels (r 20)\n",
              s.morphology.sphericity_wadell, s.morphology.sphericity_krumbein, s.morphology.roundness_wadell,
              s.morphology.corner_count, s.morphology.inscribed_radius / h);
  EXPECT_GE(s.morphology.sphericity_wadell, 0.98);
  EXPECT_LE(s.morphology.sphericity_wadell, 1.005);
  EXPECT_NEAR(s.morphology.sphericity_krumbein, 1.0, 0.01);
  EXPECT_GE(s.morphology.roundness_wadell, 0.98);
  // The zero level of a raster's EDT wanders by up to ~0.15 voxel with the normal's direction,
  // and the inscribed sphere touches the lowest point.
  EXPECT_NEAR(s.morphology.inscribed_radius / h, 20.0, 0.2);
  EXPECT_LT(s.morphology.inscribed_centre.norm(), 0.2 * h);
}

TEST(Morphology, SphereAtSampleResolution) {
  // The sample's grains are ~22 voxels across: a sphere there is still round and nearly spherical
  // (the curvature scale is then 2.75 voxels, and the staircase bias of κ1 a few percent).
  const GrainShape s = make_sphere(1e-3, 22);
  std::printf("sphere 22 vox/d: Wadell %.4f, roundness %.4f (%d corners)\n", s.morphology.sphericity_wadell,
              s.morphology.roundness_wadell, s.morphology.corner_count);
  EXPECT_GE(s.morphology.sphericity_wadell, 0.98);
  EXPECT_GE(s.morphology.roundness_wadell, 0.95);
}

TEST(Morphology, BoxIsLessRoundThanASphere) {
  // A box's edges are rounded only by the voxels and the smoothing while its inscribed sphere has
  // the smallest half-extent (here 10 voxels). Measured at the curvature scale σc = 0.25 r_in,
  // an edge looks about 2σc round and each corner takes in its flanks, so a sharp box comes out
  // near 0.5 at any resolution: clearly below a sphere's ≈ 1.
  const GrainShape b = make_box(Eigen::Vector3d(1.0, 0.8, 0.5) * 1e-3, 2 * std::cbrt(6 * 8 * 0.4 / M_PI) * 10);
  const double h = b.phi.spacing();
  std::printf("box: roundness %.4f (%d corners), r_in %.2f voxels, Wadell %.4f (exact %.4f)\n",
              b.morphology.roundness_wadell, b.morphology.corner_count, b.morphology.inscribed_radius / h,
              b.morphology.sphericity_wadell,
              std::cbrt(M_PI) * std::pow(6 * 8 * 0.4, 2.0 / 3.0) / (8 * (0.8 + 0.5 + 0.4)));
  const GrainShape s = make_sphere(1e-3, 40);
  EXPECT_LT(b.morphology.roundness_wadell, s.morphology.roundness_wadell - 0.3);
  EXPECT_LT(b.morphology.roundness_wadell, 0.6);
  EXPECT_GE(b.morphology.corner_count, 1);
  EXPECT_NEAR(b.morphology.inscribed_radius / (0.5e-3), 1.0, 0.05);
  // Wadell sphericity of a sharp 2:1.6:1 box is π^(1/3)(6V)^(2/3)/A = 0.772. Smoothing rounds the
  // edges to a radius ρ of about a voxel, which removes (2 − π/2)ρ of area per unit edge length
  // (~7 % here) and more at the corners, so the level set's box is rounder: between 0.772 and
  // 0.772/0.9.
  const double sharp = std::cbrt(M_PI) * std::pow(6 * 8 * 0.4, 2.0 / 3.0) / (8 * (0.8 + 0.5 + 0.4));
  EXPECT_GT(b.morphology.sphericity_wadell, sharp);
  EXPECT_LT(b.morphology.sphericity_wadell, sharp / 0.9);
}

TEST(Morphology, WadellSphericityOfAnEllipsoid) {
  // Semi-axes 1.2 : 0.8 : 0.5 at the sample's resolution (22 voxels across the equivalent
  // diameter). Exact surface area from Legendre's form with incomplete elliptic integrals
  // (a ≥ b ≥ c, φ = acos(c/a), k² = a²(b² − c²)/(b²(a² − c²))):
  // A = 2πc² + 2πab/sin φ · (E(φ, k) sin²φ + F(φ, k) cos²φ); ψ = 0.9050. Marching tetrahedra on
  // the smoothed φ are within 1 % (voxel-face counting would be ~40 % off).
  const double a = 1.2e-3, b = 0.8e-3, c = 0.5e-3;
  const GrainShape s = make_ellipsoid(Eigen::Vector3d(a, b, c), 22);
  const double phi = std::acos(c / a), k = std::sqrt(a * a * (b * b - c * c) / (b * b * (a * a - c * c)));
  const double area = 2 * M_PI * c * c + 2 * M_PI * a * b / std::sin(phi) *
                                             (std::ellint_2(k, phi) * std::sin(phi) * std::sin(phi) +
                                              std::ellint_1(k, phi) * std::cos(phi) * std::cos(phi));
  const double exact = wadell_sphericity(4.0 / 3.0 * M_PI * a * b * c, area);
  std::printf("ellipsoid Wadell %.4f (exact %.4f), area %.4f of exact\n", s.morphology.sphericity_wadell, exact,
              s.morphology.surface_area / area);
  EXPECT_NEAR(exact, 0.9050, 1e-4);
  EXPECT_NEAR(s.morphology.sphericity_wadell / exact, 1.0, 0.01);
}
