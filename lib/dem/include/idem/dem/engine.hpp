// One DEM time step (paper eq. 3 and §2.2): broad phase on bounding spheres, node-to-surface
// contacts in parallel, a deterministic reduction, then Newton–Euler.
//
// Broad phase: Verlet lists, at the grain and at the node level.
//  - Grain pairs whose bounding spheres are within a skin S of each other (and grain–wall pairs
//    within S of the plane) are listed from a sorted cell hash; the list is rebuilt when some
//    grain's nodes may have moved more than S/2 (|Δx| + θ·r, θ its rotation angle).
//  - For each listed pair, the nodes of either grain whose signed distance to the other is below
//    a thinner skin s. A grain starts a new epoch each time its nodes may have moved s/4 from
//    where its epoch began; a pair's node lists are remade when either grain's epoch changed.
//    While both keep theirs, each moved less than s/2 since the lists were made, so no node
//    moved more than s relative to the other grain, and since φ is 1-Lipschitz no node outside
//    the lists can have reached φ < 0.
// Each step evaluates only the listed nodes; pairs with empty lists cost nothing.
//
// Integration: leapfrog with the global damping γ in its centred form,
//   v ← [(1 − γΔt/2) v + Δt F/m] / (1 + γΔt/2),  x ← x + Δt v,
// and the same for the angular momentum L (lab) with the torque and the rotational damping γ_r
// (Material::rotation_damping(): γ unless set apart); the rotation itself is the
// exact free-rigid-body splitting of Dullweber, Leimkuhler & McLachlan (1997) in the principal
// frame (rotations about body axes 1, 2, 3, 2, 1 with Strang weights), which keeps |L| and the
// lab-frame L exactly constant when there is no torque and is second order in Δt.
//
// Determinism: pairs are sorted by key, evaluated independently (their shear history is their
// own), and their forces summed in pair order, so results do not depend on the thread count.
//
// Decomposed (set_domain, domain.hpp): the engine works on the rank's owned and ghost grains,
// lists only the pairs with an owned grain (walls with owned grains), sums and integrates the
// owned grains, and sends their new states to the ranks that hold them as ghosts. The lists are
// rebuilt on every rank at once (any grain anywhere moved S/2), after the domain's exchange. Its
// statistics (stats(), wall_power()) are then this rank's share: a pair is counted on the rank
// that owns its first grain, so their sums over ranks are the serial figures.
#pragma once

#include <cstdint>
#include <vector>

#include "idem/dem/contact.hpp"
#include "idem/dem/system.hpp"

namespace idem::dem {

class Domain;

class Engine {
 public:
  // ConfigError when the system's material is out of range (Material::check).
  explicit Engine(System& system);

  // Decomposes the work over MPI ranks (null: the whole system here). Call before the first
  // step; `domain` must outlive the engine's use.
  void set_domain(Domain* domain);
  Domain* domain() const { return domain_; }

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

  // The skins of the Verlet lists as fractions of the largest bounding radius: `grain_skin` S
  // for the grain pairs, `node_skin` s for the node lists. Any positive values give the same
  // forces bit for bit (the lists are exact supersets, evaluated in node order); they trade the
  // cost of remaking lists against the nodes checked per step. Set before the first step.
  double grain_skin = 0.2;
  double node_skin = 0.005;

  std::int64_t step_count = 0;
  double time = 0;  // s

 private:
  void broad_phase();
  void build_candidates();
  double moved_since(size_t grain, const Eigen::Vector3d& x, const Eigen::Quaterniond& q) const;
  std::vector<size_t> stale_;

  System& sys_;
  Domain* domain_ = nullptr;
  std::vector<int> all_;                      // 0 .. n-1: the grains worked on without a domain
  const std::vector<int>& owned() const;      // the grains this engine integrates
  const std::vector<int>& local() const;      // and those it sees
  ContactModel model_;
  std::vector<Pair> pairs_;
  std::vector<Pair> candidates_;              // Verlet list, sorted by key
  std::vector<PairNodes> candidate_nodes_;    // node lists, aligned with candidates_
  std::vector<char> candidate_analytic_;      // aligned with candidates_: ContactModel::is_analytic
  std::vector<char> needs_epoch_;             // per grain: in a candidate with node lists
  bool analytic_built_ = false;               // model_.analytic_spheres when the lists were built
  std::vector<Eigen::Vector3d> reference_;    // positions when the grain list was built
  std::vector<Eigen::Quaterniond> reference_orientation_;
  std::vector<Eigen::Vector3d> epoch_position_;  // where each grain's epoch began
  std::vector<Eigen::Quaterniond> epoch_orientation_;
  std::vector<long> epoch_;
  double node_skin_ = 0;                       // m, s
  std::vector<const PairNodes*> pair_nodes_;  // for pairs_: their node lists (null for analytic sphere pairs)
  double skin_ = 0;                           // m
  std::vector<PairResult> results_;
  std::vector<PairHistory> history_;
  std::vector<Eigen::Vector3d> force_, torque_;
  std::vector<double> work_;                  // decomposed: each owned grain's work since the last exchange
  ContactStats stats_;
  double wall_power_ = 0;
};

// Exact free rotation of a rigid body by dt: splitting in the principal frame (see above).
void free_rotation(Grain& grain, double dt);

// Newton–Euler update of one grain with total force and torque (lab), the damping gamma of its
// translation and gamma_r of its rotation (1/s).
void integrate(Grain& grain, const Eigen::Vector3d& force, const Eigen::Vector3d& torque, double dt, double gamma,
               double gamma_r);

}  // namespace idem::dem
