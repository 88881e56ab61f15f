// The rigid-body velocity imposed in the fluid where grains cover it (paper §2.3, step 2 of the
// fully resolved scheme, eqs. 22–23), on the MAC faces of the cfd grid.
//
// Eq. 23 gives the velocity of the solid at x as u_p = v_p + r × ω_p; with ω the angular
// velocity and r = x − x_c that is the wrong sign (it is −ω × r), so this implements the rigid
// body's u_p(x) = v + ω × (x − x_c), v and ω the grain's (lab frame), x_c its centre of mass.
//
// Partly covered faces. The paper sets û to u_p "in the particle area"; at a face whose control
// volume the grain fills only in part (solid fraction α, solid_fraction.hpp), the velocity is
// the volume-weighted blend of the fully resolved methods (Patankar et al. 2000; the void
// fraction blend of CFDEMcoupling's resolved solver): u = (1 − α) û + α u_p, which is u_p where
// α = 1. Where several grains share a face (contacts), grain g's weight is
//   w_g = α_g / max(1, Σ_g' α_g'),     u = û + Σ_g w_g (u_p,g − û),
// i.e. the blend above for one grain, and the fraction-weighted mean of the grains' velocities
// once the face is full. Only interior faces are set: boundary faces keep the boundary's velocity.
//
// That is Imposition::kBlend. Applied in every stage of every step, the blend keeps pulling a
// partly covered face towards u_p, so over many stages the fluid held rigid grows towards every
// face with α > 0 (by how much depends on the time step: the fluid's own update pulls the face
// back by O(Δt) each stage). Imposition::kThreshold is the staircase that avoids it: a face takes
// the rigid velocity when its control volume is at least t solid (Σ_g' α_g' ≥ t; with t = ½ for
// a smooth surface when the face centre lies inside), as
//   w_g = α_g / Σ_g' α_g'  if Σ_g' α_g' ≥ t,  else 0,
// and keeps û otherwise: the fluid held rigid is the same union of faces in any number of
// stages. t is CouplingOptions::threshold, 0.15 by default (coupled_step.hpp says why). Imposition::kInterpolated (interpolated_velocity.hpp) reconstructs the
// fluid velocity linearly from the surface instead. What each gives for one sphere at 8 cells per
// diameter (tests/unit/coupling/test_coupled_step*.cpp; C_m from the initial acceleration, the
// torque of a sphere spinning at Re 0.1 against 8πμa³Ω, the settling velocity at Re ≈ 1 against
// Schiller–Naumann with the Haberman–Sayre wall factor):
//                      C_m (0.507 in the box)   torque / Stokes   periodic-array drag / Hasimoto
//   kThreshold, t = ½  0.56                     0.80              0.906 (4 cells per d: 0.81)
//   kThreshold, 0.15   0.57 (0.70 without the   1.026             1.001 (4 cells per d: 0.988)
//                      shell subtraction)
//   kBlend             1.28 and growing         1.00 (Δt 2.5 ms)
//   kInterpolated      1.28                     1.07              (unstable at 4 cells per d)
// (The settling velocity at Re ≈ 1 in a closed duct once stood in the last column: 1.26, 1.15,
// 1.10 of Schiller–Naumann with Haberman & Sayre's Stokes wall factor; at that Re the walls lie
// beyond the Oseen length and the factor overstates them, test_coupled_step_slow.cpp.)
// With t = ½ the staircase's no-slip sits about a quarter cell inside the surface, hence its low
// torque and drag; 0.15 puts it at the surface, and holds a thin shell of fluid outside it,
// whose added mass the coupled step subtracts (coupled_step.hpp). The blend and the reconstruction
// hold fluid outside the surface that moves with the grain at every stage, which makes the
// explicit coupling's added-mass lag unstable already near ρ_s/ρ_f ≈ C_m ≈ 1.3
// (coupled_step.hpp); the staircase converges at first order in h/d and is the one stable at the
// density ratios the coupling must handle.
//
// Eq. 22's force density on the fluid is f = ρ (u − û)/Δt. What each grain gives the fluid,
//   ΔP_g = ρ V Σ_f w_g,f (u_p,g − û)_f e_a(f),    ΔL_g = ρ V Σ_f (x_f − x_c) × e_a(f) w_g,f (u_p,g − û)_f,
// (V the cell volume, e_a(f) the axis of face f's component) is returned, so that the
// hydrodynamic force on the grain is its reaction −ΔP_g/Δt (hydrodynamic_force.hpp).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "idem/cfd/grid.hpp"
#include "idem/coupling/solid_fraction.hpp"
#include "idem/dem/system.hpp"
#include "idem/io/options.hpp"

namespace idem::cfd {
class FluidSolver;
}

namespace idem::coupling {

// u_p(x) = v + ω × (x − x_c) (m/s) of a grain at the lab point x (m); uses the grain's velocity
// and its derived angular_velocity (kept current by the DEM; set_angular_velocity in tests).
inline Eigen::Vector3d rigid_velocity(const dem::Grain& grain, const Eigen::Vector3d& x) {
  return grain.velocity + grain.angular_velocity.cross(x - grain.position);
}

// Centre of face (axis; i, j, k) of the cfd grid (m).
Eigen::Vector3d face_position(const cfd::Grid& grid, int axis, const std::array<int, 3>& face);

// The three face-velocity components (m/s) in cfd/grid.hpp's padded layout: velocity(0..2).
using FaceVelocities = std::array<cfd::Field*, 3>;
using ConstFaceVelocities = std::array<const cfd::Field*, 3>;

// How a partly covered face takes the rigid velocity (see above).
enum class Imposition {
  kBlend,      // u = û + Σ_g w_g (u_p,g − û), w_g = α_g / max(1, Σ α)
  kThreshold,  // the same with w_g = α_g / Σ α where Σ α ≥ t (threshold), else untouched
  kInterpolated,  // sharp interface: rigid inside, linear reconstruction outside
                  // (interpolated_velocity.hpp; impose_rigid_velocity refuses it)
};
// The rules' one name table ("threshold", "interpolated", "blend"), for coupling.imposition.
const config::Choices<Imposition>& impositions();
const char* imposition_name(Imposition rule);  // its name in impositions()
// The rule named `name`; ConfigError naming `where`, listing the valid names (and the closest) otherwise.
Imposition parse_imposition(const std::string& name, const std::string& where);
// Grain g's weight w_g at a face where its fraction is `fraction` and all grains' sum is `sum`
// (kInterpolated: the grain's share of the face's control volume, as kBlend); kThreshold holds
// the faces whose control volume is at least `threshold` solid (½ above; CouplingOptions).
inline double imposition_weight(Imposition rule, double fraction, double sum, double threshold = 0.5) {
  if (rule == Imposition::kThreshold) return sum >= threshold ? fraction / sum : 0.0;
  return fraction / (sum > 1.0 ? sum : 1.0);
}

// Momentum (kg m/s) and angular momentum about the grain's centre of mass (kg m²/s) that an
// imposition gave the fluid, per grain, lab frame.
struct MomentumExchange {
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();
};

// Imposes every grain's rigid-body velocity on the faces it covers (the rule above), reading û
// from `u` before writing any face, so the order of the grains does not matter. `coverage` must
// have been updated with `system`'s current positions. density: ρ_f (kg/m³).
// ConfigError: fields missing or not laid out for the coverage's grid, a grain count that is
// not the coverage's, ρ_f not > 0. NumericalError naming the grain and the face when û or u_p is
// not finite.
std::vector<MomentumExchange> impose_rigid_velocity(const SolidCoverage& coverage, const dem::System& system,
                                                    const FaceVelocities& u, double density,
                                                    Imposition rule = Imposition::kBlend, double threshold = 0.5);
// The same on a solver's velocity (its density; its grid must be the coverage's), as its
// velocity constraint would call it (cfd/solver.hpp) before each stage's projection.
std::vector<MomentumExchange> impose_rigid_velocity(const SolidCoverage& coverage, const dem::System& system,
                                                    cfd::FluidSolver& solver, Imposition rule = Imposition::kBlend,
                                                    double threshold = 0.5);

// Checks shared by the coupling's functions (ConfigError with the reason).
void check_fields(const SolidCoverage& coverage, const ConstFaceVelocities& u, const char* what);
void check_grains(const SolidCoverage& coverage, const dem::System& system);
void check_same_grid(const cfd::Grid& a, const cfd::Grid& b);

}  // namespace idem::coupling
