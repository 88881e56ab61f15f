// Spatial decomposition of the DEM over MPI ranks (issue 8): blocks by recursive coordinate
// bisection, ghost grains, migration.
//
// Every rank holds the whole System: the shapes once per rank (they are the memory that
// matters: level sets and nodes), and every grain's static data (shape, mass, inertia, fixed),
// indexed by its global number. The moving state of a grain (position, orientation, velocity,
// angular momentum) is current only where the grain is *owned* (its centre lies in the rank's
// block when the Verlet lists were last made) or a *ghost* (within the contact cut-off of the
// block: a ghost carries state only). Elsewhere it is stale and never read.
//
// Blocks: recursive coordinate bisection of the grains' centres, weighted by their work. The
// ranks [r0, r1) are split into ⌊n/2⌋ and the rest, and their grains cut across the longest
// extent of their bounding box where the low side holds the matching share of the work, down to
// one rank per block. A grain's work is 1 per step plus half the node checks of each of its pairs
// (all of them for a wall pair) since the last exchange, as the engine counts them (at the
// start, 1 each): a dense deposit weighs more than grains in flight; so a tall column is cut across its
// height first, a spread deposit along its length, and any rank count is allowed (the blocks
// are boxes, some of them unbounded outwards). Every rank builds the same tree from the same
// positions.
//
// The engine (engine.hpp) works on owned and ghost grains: it lists the pairs with at least one
// owned grain, evaluates them, sums the forces on the owned ones and integrates those. A pair
// across a block boundary is evaluated on both ranks (each keeps its force on its own grain and
// the same shear history), so no force crosses ranks and no reverse communication is needed.
//
// Communication:
//  - after every step, each owned grain's new state goes to the ranks where it is a ghost
//    (point to point with the neighbours, update_ghosts);
//  - when the Verlet lists are rebuilt (a collective decision: some grain moved S/2), grains
//    whose centre left the block migrate to their new owner with their shear histories, the
//    blocks are re-cut from all grains' centres when the load is out of balance by more than
//    `rebalance_tolerance`, and the ghost lists are made anew (exchange);
//  - reductions of the statistics and observables (reduce_sum: to rank 0, then broadcast, so
//    that every rank takes the same decision from the same bits).
//
// Reproducibility: the cut-off is the broad phase's own (the largest bounding diameter plus the
// skin), so every pair the serial broad phase lists that involves an owned grain is listed here,
// and its partners' states are the serial ones. Forces on a grain are summed in the global pair
// key order, as in the serial engine; the trajectories are therefore those of the serial run bit
// for bit, at any rank count. Sums over grains (kinetic energies, elastic energy, the energy
// check) are added in another order and agree with the serial ones to rounding (1e-15 relative).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "idem/dem/contact.hpp"
#include "idem/dem/system.hpp"

namespace idem::dem {

// Time and traffic of the decomposition, for the cost model (bench_mpi).
struct DomainStats {
  double seconds_halo = 0;       // update_ghosts
  double seconds_exchange = 0;   // migration, rebalancing and ghost lists
  double seconds_reduce = 0;     // reduce_sum, gather
  std::int64_t halo_messages = 0, halo_bytes = 0;   // sent by this rank
  std::int64_t exchanges = 0, migrated = 0, rebalances = 0;
  std::int64_t exchange_bytes = 0;
};

class Domain {
 public:
  // Over MPI_COMM_WORLD (MPI must be initialised). ConfigError for more ranks than grains.
  explicit Domain(int grains);

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }

  // Blocks re-cut when the most loaded rank's work exceeds (1 + this) × the mean.
  double rebalance_tolerance = 0.1;
  // The axes the bisection may cut across (set before begin()): all three (blocks), or one only
  // (slabs: e.g. x alone for a column that spreads along x).
  std::array<bool, 3> cut_axes{true, true, true};

  // The first partition, from the whole initial state (every rank has it): the blocks of the
  // grains' centres, ownership, no ghosts yet (exchange makes them).
  void begin(const System& sys);

  // At a list rebuild (collective): migration with histories, rebalancing, new ghost lists for
  // the contact cut-off `cutoff` (m). `history` is the engine's, sorted by key.
  // `work` (per grain, global index; read for the owned ones; null: 1 each) weighs the re-cut.
  void exchange(System& sys, std::vector<PairHistory>& history, double cutoff, const std::vector<double>* work = nullptr);

  // After the owned grains moved (collective): their states to the ranks where they are ghosts.
  void update_ghosts(System& sys);

  // Every grain's current state on every rank (collective), e.g. at the end of a run.
  void gather_all(System& sys);
  // Rank 0's System gets every grain's current state (the others' are unchanged); collective.
  void gather_to_root(System& sys);

  // Rank 0 gets every rank's shear histories merged (sorted by key, one per pair; others
  // unchanged); collective. For checkpoints.
  void gather_histories(std::vector<PairHistory>& history) const;

  // True on every rank when `v` is true on any (collective).
  bool any(bool v) const;
  // Element-wise sums over ranks, the same bits on every rank (collective).
  void reduce_sum(double* v, int n) const;
  void reduce_sum(std::vector<double>& v) const { reduce_sum(v.data(), static_cast<int>(v.size())); }
  // The largest `value` over ranks with its two tags (the lowest rank wins a tie); collective.
  void reduce_max(double& value, int& tag1, int& tag2) const;
  // Every rank gets rank `from`'s string (collective).
  std::string broadcast(const std::string& text, int from) const;

  const std::vector<int>& owned() const { return owned_; }  // global indices, ascending
  const std::vector<int>& local() const { return local_; }  // owned and ghosts, ascending
  bool is_owned(int i) const { return role_[i] == kOwned; }
  bool is_local(int i) const { return role_[i] != kNone; }
  int owner_of(const Eigen::Vector3d& x) const;
  // The cuts, root first: "z = 0.0256 m, x = 0.0031 m, …".
  std::string describe_cuts() const;
  int ghosts() const { return static_cast<int>(local_.size() - owned_.size()); }

  const DomainStats& stats() const { return stats_; }

 private:
  enum Role : char { kNone = 0, kOwned = 1, kGhost = 2 };
  // The bisection tree of `points` (every rank the same), and the ranks whose block lies within
  // `reach` of x along every cut (a superset of those within that distance).
  struct Node {
    int axis = -1;      // −1: a leaf
    double at = 0;      // m: x[axis] < at goes low
    int low = -1, high = -1;
    int rank = -1;      // a leaf's rank
  };
  struct Weighted {
    Eigen::Vector3d x;
    double w;
  };
  void build_tree(std::vector<Weighted> points);
  int build(std::vector<Weighted>& points, std::size_t begin, std::size_t end, int r0, int r1);
  void ranks_near(const Eigen::Vector3d& x, double reach, int node, std::vector<int>& out) const;
  void set_roles(const std::vector<int>& owned, const std::vector<int>& ghosts);

  int rank_ = 0, size_ = 1, n_ = 0;
  std::vector<Node> tree_;
  std::vector<char> role_;
  std::vector<int> owned_, local_;
  std::vector<std::vector<int>> send_;   // per rank: owned grains that are ghosts there
  std::vector<std::vector<int>> recv_;   // per rank: its grains that are ghosts here
  DomainStats stats_;
};

}  // namespace idem::dem
