// One DEM time step (paper eq. 3 and §2.2): broad phase on bounding spheres, node-to-surface
// contacts in parallel, a deterministic reduction, then Newton–Euler.
//
// Broad phase: Verlet candidate lists. Pairs whose bounding spheres are within a skin of each
// other (and grain–wall pairs within the skin of the plane) are listed from a sorted cell hash;
// the list is rebuilt only when some grain has moved more than half the skin since it was
// built, and each step keeps the candidates whose spheres actually overlap. Pairs apart cost
// nothing but that test.
//
// Integration: leapfrog with the centred global damping of DESIGN §4,
//   v ← [(1 − γΔt/2) v + Δt F/m] / (1 + γΔt/2),  x ← x + Δt v,
// and the same for the angular momentum L (lab) with the torque; the rotation itself is the
// exact free-rigid-body splitting of Dullweber, Leimkuhler & McLachlan (1997) in the principal
// frame (rotations about body axes 1, 2, 3, 2, 1 with Strang weights), which keeps |L| and the
// lab-frame L exactly constant when there is no torque and is second order in Δt.
//
// Determinism: pairs are sorted by key, evaluated independently (their shear history is their
// own), and their forces summed in pair order, so results do not depend on the thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "idem/dem/contact.hpp"
#include "idem/dem/system.hpp"

namespace idem::dem {

class Engine {
 public:
  explicit Engine(System& system);

  // Advances the system by dt (s).
  void step(double dt);

  // Contact forces at the current state (without moving anything), for tests and output.
  // Each grain's derived state (Grain::update_derived) must be current, as integrate(),
  // System::assign_mass_properties() and the Grain setters leave it.
  void compute_forces(double dt);

  const ContactStats& stats() const { return stats_; }
  const std::vector<Pair>& pairs() const { return pairs_; }
  // Total force and torque on each grain from the last compute_forces (contacts, gravity, external).
  const std::vector<Eigen::Vector3d>& forces() const { return force_; }
  const std::vector<Eigen::Vector3d>& torques() const { return torque_; }
  // Shear histories, sorted by pair key (checkpoints save and restore them).
  std::vector<PairHistory>& history() { return history_; }

  // Power delivered to the grains by moving walls in the last compute_forces (W).
  double wall_power() const { return wall_power_; }

  ContactModel& contact_model() { return model_; }
  std::int64_t step_count = 0;
  double time = 0;  // s

 private:
  void broad_phase();
  void build_candidates();

  System& sys_;
  ContactModel model_;
  std::vector<Pair> pairs_;
  std::vector<Pair> candidates_;              // Verlet list, sorted by key
  std::vector<Eigen::Vector3d> reference_;    // positions when the list was built
  double skin_ = 0;                           // m
  std::vector<PairResult> results_;
  std::vector<PairHistory> history_;
  std::vector<Eigen::Vector3d> force_, torque_;
  ContactStats stats_;
  double wall_power_ = 0;
};

// Exact free rotation of a rigid body by dt: splitting in the principal frame (see above).
void free_rotation(Grain& grain, double dt);

// Newton–Euler update of one grain with total force and torque (lab) and damping gamma (1/s).
void integrate(Grain& grain, const Eigen::Vector3d& force, const Eigen::Vector3d& torque, double dt, double gamma);

}  // namespace idem::dem
