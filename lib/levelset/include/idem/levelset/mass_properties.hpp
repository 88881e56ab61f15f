// Mass properties from a level set (paper §2.1, last paragraph; Kawamoto et al. 2016, §2.2):
// volume, centre of mass and inertia tensor are integrals of the smoothed Heaviside H_ε(−φ) over
// the grid nodes, not voxel counts:
//
//   H_ε(x) = 0 for x < −ε,  ½ (1 + x/ε + sin(πx/ε)/π) for |x| ≤ ε,  1 for x > ε,
//   V = Σ H_ε(−φ_i) ΔV,   c = Σ H_ε(−φ_i) x_i ΔV / V,   I = Σ H_ε(−φ_i) (|r_i|² 1 − r_i r_iᵀ) ΔV,
//
// with ε ≈ 1.5 grid spacings (Kawamoto's choice). Inertia is per unit density (m⁵).
//
// Smearing the interface over ±ε biases every integral ∫f by (⟨t²⟩/2)∮(∂f/∂n + κ f) dA, with
// ⟨t²⟩ = ε²(1/3 − 2/π²) the second moment of δ_ε = H_ε' and κ = κ1 + κ2 the curvature sum:
// for a sphere of radius R, +3⟨t²⟩/R² in volume and +10⟨t²⟩/R² in inertia, 0.2 % and 0.7 %
// at R = 20 grid spacings. With `second_order` (the default) that term is estimated with the
// same regularised delta, δ_ε(φ)|∇φ| ΔV ≈ dA, and subtracted, which leaves O(ε⁴/R⁴) + quadrature
// error; it uses ∇φ and the Hessian from central differences at the nodes with |φ| < ε.
#pragma once

#include <Eigen/Core>

#include "idem/levelset/field.hpp"

namespace idem::levelset {

// The smoothed Heaviside H_ε(x) and its derivative δ_ε(x) = (1 + cos(πx/ε)) / (2ε) on |x| < ε.
double heaviside(double x, double eps);
double smoothed_delta(double x, double eps);
// ⟨t²⟩ = ∫ t² δ_ε(t) dt = ε² (1/3 − 2/π²).
double delta_second_moment(double eps);

struct MassProperties {
  double volume = 0;                                    // m³
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();   // m, in the field's frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();    // m⁵, per unit density, about the centroid
  double interface_area = 0;                            // m², Σ δ_ε(φ)|∇φ| ΔV (regularised, biased by 4π⟨t²⟩)
};

// Integrates over every node of `field`, whose values are φ + shift (m). eps: Heaviside
// half-width (m).
MassProperties mass_properties(const SampledField& field, double eps, bool second_order = true, double shift = 0);

// Volume only (same quadrature), for the volume-preserving shift.
double level_set_volume(const SampledField& field, double eps, bool second_order = true, double shift = 0);

// The constant c for which φ + c encloses `target_volume` (m³), by safeguarded Newton on the
// volume above, searched within ±max_shift (m). NumericalError if the target cannot be reached.
double volume_preserving_shift(const SampledField& field, double eps, double target_volume, double max_shift,
                               bool second_order = true);

// Principal axes: rotation R whose columns are the body axes in the field's frame, right-handed,
// sorted by ascending principal moment (body x: smallest moment, the longest axis); moments the
// eigenvalues in that order. Each of the first two columns has its largest component positive.
struct PrincipalFrame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();
};
PrincipalFrame principal_frame(const Eigen::Matrix3d& inertia);

// Semi-axes a ≥ b ≥ c of the ellipsoid with the same volume-normalised principal moments
// I1 ≤ I2 ≤ I3: a² = 5(I2 + I3 − I1)/(2V), b² = 5(I1 + I3 − I2)/(2V), c² = 5(I1 + I2 − I3)/(2V)
// (a solid ellipsoid has I1 = V(b² + c²)/5 and cyclic). Negative squares are clamped to 0.
Eigen::Vector3d equivalent_ellipsoid(const Eigen::Vector3d& moments, double volume);

}  // namespace idem::levelset
