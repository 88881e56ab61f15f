// The solid fraction of the fluid cells, grain by grain, from the grains' level sets: the
// particle identification of the paper's §2.3 (the three steps after eq. 33, Figs. 4–5), and the
// solid fraction of the MAC face control volumes where the coupling imposes the rigid-body
// velocity of eq. 23 (rigid_velocity.hpp).
//
// Steps 1–2, sub-cubes and the 8-corner rule. Each fluid cell is divided into n × n × n
// sub-cubes aligned with it (cuboids when the cell is one). The grain's φ is evaluated at the
// sub-cube corners: x_body = Rᵀ(x − x_c), trilinear interpolation on its level set
// (levelset::Grid::value, positive beyond the grid's box). With φ_1 … φ_8 a sub-cube's corner
// values, its solid fraction is
//
//   CornerRule::kCornerCount (the paper's rule, the default):
//       s = #{m : φ_m < 0} / 8      ("one vertex inside contributes one-eighth of the cube volume")
//   CornerRule::kLevelSetWeighted (Kempe & Fröhlich 2012, J. Comput. Phys. 231, 3663, their
//       level-set volume fraction of a cell from its eight corners):
//       s = Σ_m max(−φ_m, 0) / Σ_m |φ_m|      (0 when every φ_m is 0)
//
// φ = 0 counts as outside, as in the contact (φ < 0 is inside). A cell's fraction is the mean of
// its n³ sub-cube fractions; it stands for the indicator δ_Ωp of eq. 32 in eqs. 31–33
// (hydrodynamic_force.hpp). The paper numbers none of steps 1–3. The paper cuts the *particle* into cubes of its own grid and hands
// each cube's volume to the fluid cells by the overlap of cube and cell (its Fig. 4); cutting the
// *fluid cell* instead puts every sub-cube in exactly one cell, so the overlap is exact for any
// orientation of the grain, and the cost follows the fluid's resolution.
// Summed over a grain, the corner-count rule is h_s³ × (number of sub-cube corners inside):
// lattice-point counting, whose error for one placement fluctuates with where the surface falls
// between lattice points. Averaged over placements both rules converge at second order in the
// sub-cube size; on a sphere the weighted rule's mean error is about twice the count's.
// tests/unit/coupling/test_solid_fraction.cpp measures both.
//
// A cell provably uniform is not subdivided (options.skip_uniform_cells): the trilinear
// interpolant of the grain's samples has |∂φ/∂x_a| ≤ L_a, the largest difference of neighbouring
// samples along body axis a over the spacing (measured once per shape), so within a cell whose
// corners lie in the level set's box φ differs from its value at the centre by at most
// |L|·(half the cell diagonal). A cell with φ_centre < −|L|·r_cell is solid (fraction 1) and one
// with φ_centre ≥ |L|·r_cell is empty, exactly what the sub-cubes would give; so is a cell wholly
// beyond the shape's bounding sphere (dem::Shape::bounding_radius encloses the solid).
// Otherwise the level set's samples around the cell decide when they can: the trilinear value at
// a point is a convex combination of the eight samples of the level-set cell holding it, so a cell
// whose body-frame box meets no level-set cell with a negative sample is empty, and one whose box
// lies in the level set's box with every such sample negative by more than 1e-9 of the shape's
// largest |φ| (a margin far beyond the interpolation's rounding) is solid; again exactly what the
// sub-cubes would give, by either rule.
// With the corner-count rule the fill needs only the sign of φ at a corner, which it takes from
// the contact's query (levelset::Grid::inside_query: its coarse map settles most outside points
// without interpolating; same sign as value()).
//
// Step 3, the flood fill. The fill starts at the cell holding the grain's centre of mass and,
// when options.seed_from_nodes, at the cells holding its surface nodes (the paper adds the nodes
// for its parallel runs; here they also catch a grain whose centre of mass lies outside its
// solid, and can reach parts that meet the rest only across an edge or a corner of a cell). A cell with
// a positive fraction belongs to the grain and its six neighbours are examined; a cell with none
// ends the search there. No cell beyond the grain's bounding sphere plus one cell is ever
// evaluated: the work follows the grains.
//
// Faces. The velocity component along axis a lives on the faces normal to a (cfd/grid.hpp); the
// control volume of face (a; i, j, k) is the upper half (along a) of cell i−1 and the lower half
// of cell i. With n even both halves are unions of sub-cubes, so each cell also records the solid
// in its lower and upper half along each axis and a face's fraction is exact under the same rule.
// Faces on the box's boundary (index 0 or n_a along a) are left out: their normal velocity is the
// boundary condition's. Periodic boundaries are not wrapped: solid beyond the box is not counted.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "idem/cfd/grid.hpp"
#include "idem/dem/system.hpp"
#include "idem/io/options.hpp"

namespace idem::coupling {

// How a sub-cube's solid fraction follows from φ at its eight corners (see above).
enum class CornerRule {
  kCornerCount,       // the paper's: inside corners / 8
  kLevelSetWeighted,  // Kempe & Fröhlich 2012: Σ max(−φ, 0) / Σ |φ|
};
// The rules' one name table ("corner_count", "level_set_weighted").
const config::Choices<CornerRule>& corner_rules();
const char* corner_rule_name(CornerRule rule);  // its name in corner_rules()
// The rule named `name`; ConfigError naming `where`, listing the valid names (and the closest) otherwise.
CornerRule parse_corner_rule(const std::string& name, const std::string& where);

// coupling.solid_fraction (read by CouplingOptions, coupled_step.hpp).
struct SolidFractionOptions {
  int subdivisions = 4;                  // sub-cubes per cell edge, n; even, 2 … 64
  CornerRule rule = CornerRule::kCornerCount;
  bool seed_from_nodes = true;           // the fill also starts from the surface nodes' cells
  bool skip_uniform_cells = true;        // provably solid or empty cells take 1 or 0 directly
  bool record_examined = false;          // keep the list of cells the fill evaluated (diagnostics)
  // A grain whose surface has moved by at most this many cells (of the smallest spacing) since
  // its coverage was computed keeps that coverage: |Δx| + θ·r_bound ≤ reuse_tolerance·h, θ the
  // angle it turned. Grains at rest (most of a deposit) then cost nothing; the coverage of a
  // slowly creeping grain lags it by at most this much, small beside the sub-cube quadrature's
  // own error (~h/subdivisions). 0: recompute every grain every time.
  double reuse_tolerance = 0.01;
  // The keys (all but record_examined), their ranges and rules (options.hpp).
  static const config::OptionTable<SolidFractionOptions>& options();
  // ConfigError "coupling.solid_fraction.KEY: ..." unless every value is usable, in the words a
  // bad YAML value gets.
  void check() const;
};

// One grain's solid in one fluid cell, as fractions of the cell's volume.
struct CellFraction {
  std::array<int, 3> cell{0, 0, 0};  // (i, j, k)
  double fraction = 0;               // in [0, 1]
  // half[a][0], half[a][1]: the solid in the lower and upper half of the cell along axis a,
  // each as a fraction of the whole cell's volume (so half[a][0] + half[a][1] = fraction).
  std::array<std::array<double, 2>, 3> half{};
};

// One grain's solid in the control volume of one interior MAC face.
struct FaceFraction {
  int axis = 0;                      // the velocity component this face carries
  std::array<int, 3> face{0, 0, 0};  // (i, j, k) in cfd/grid.hpp's face indexing; 1 ≤ index[axis] ≤ n_axis − 1
  double fraction = 0;               // in (0, 1], of the cell volume
};

struct GrainCoverage {
  std::vector<CellFraction> cells;  // cells with solid (fraction > 0), by linear index i + n_x(j + n_y k)
  std::vector<FaceFraction> faces;  // interior faces with solid, by (axis, k, j, i)
  double volume = 0;                // m³, Σ fraction · V_cell
  std::size_t examined = 0;         // cells the fill evaluated, those found empty included
  std::vector<std::array<int, 3>> examined_cells;  // those cells, when options.record_examined
};

// φ-based solid fraction of one cell of `grid` for one grain (shape placed at the grain's
// position and orientation), by the sub-cube rule above, always subdivided. The building block
// of the fill; for checks and tests. ConfigError for bad options or a cell outside the grid;
// NumericalError when φ is not finite at a sub-cube corner.
CellFraction cell_solid_fraction(const dem::Shape& shape, const dem::Grain& grain, const cfd::Grid& grid,
                                 const std::array<int, 3>& cell, const SolidFractionOptions& options = {});

// The coverage of a fluid grid by all grains of a system, recomputed by update() whenever the
// grains have moved. Keeps dense per-cell and per-face sums, but update() touches only the
// entries that the grains cover now or covered before.
class SolidCoverage {
 public:
  // ConfigError when the grid (cells ≥ 1, finite lo < hi) or the options are not usable.
  explicit SolidCoverage(const cfd::Grid& grid, SolidFractionOptions options = {});

  // Recomputes every grain's coverage (in parallel over grains). NumericalError naming the grain
  // when its state is not finite, its centre of mass lies outside the fluid box, φ is not finite,
  // or solid turns up beyond its shape's bounding radius; ConfigError for a bad shape index.
  void update(const dem::System& system);
  // Shared over the MPI ranks (a distributed fluid, coupled_step.hpp): update() is then
  // collective; the grains to recompute are dealt round-robin over the ranks, and each rank's
  // results are gathered on all (MPI_Allgatherv), so every rank holds every grain's coverage, the
  // one a serial update computes bit for bit. (examined_cells is not gathered.)
  void set_shared(bool shared) { shared_ = shared; }

  const cfd::Grid& grid() const { return grid_; }
  const SolidFractionOptions& options() const { return options_; }
  std::size_t grain_count() const { return grains_.size(); }
  const GrainCoverage& grain(std::size_t g) const { return grains_.at(g); }
  const std::vector<GrainCoverage>& grains() const { return grains_; }

  // Total solid fraction of cell (i, j, k): Σ over grains, clamped to [0, 1].
  double cell_fraction(int i, int j, int k) const { return cell_fraction_[cell_index(i, j, k)]; }
  // The same for every cell, [k][j][i] (x fastest), as cfd::FluidSolver::cell_pressures.
  const std::vector<double>& cell_fractions() const { return cell_fraction_; }
  // Σ over grains of the face fractions of face (axis; i, j, k), not clamped (above 1 where
  // grains overlap); 0 on boundary faces.
  double face_sum(int axis, int i, int j, int k) const { return face_sum_[axis][face_index(axis, i, j, k)]; }
  // Largest Σ over grains of a cell's fractions before clamping (> 1: grains overlap there).
  double max_cell_sum() const { return max_cell_sum_; }
  // Grains whose coverage the last update() computed (the others kept theirs: reuse_tolerance).
  std::size_t recomputed() const { return recomputed_; }

 private:
  // set_shared: gathers the coverages of the grains `todo` (ascending) computed on their ranks.
  void gather_shared(const std::vector<std::size_t>& todo, int rank, int ranks);
  bool shared_ = false;
  std::size_t cell_index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * grid_.cells[1] + j) * grid_.cells[0] + i;
  }
  std::size_t face_index(int axis, int i, int j, int k) const {
    const std::size_t fx = grid_.cells[0] + (axis == 0), fy = grid_.cells[1] + (axis == 1);
    return (static_cast<std::size_t>(k) * fy + j) * fx + i;
  }
  // The gradient bound of a shape's samples, measured (and the samples checked to be finite) the
  // first time update() sees them; identified by storage, size, spacing, origin and a hash of
  // some samples, so that shapes must not be edited in place while the coverage is in use.
  struct ShapeBound {
    const float* data = nullptr;
    std::size_t size = 0;
    double spacing = 0;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    std::uint64_t fingerprint = 0;
    double gradient_bound = 0;  // |L| (m of φ per m)
    double deep = 0;            // m: below −deep a sample is deep (solid_fraction.cpp), 1e-9 of the largest |φ|
  };

  cfd::Grid grid_;
  SolidFractionOptions options_;
  std::vector<GrainCoverage> grains_;
  std::vector<double> cell_sum_, cell_fraction_;
  std::array<std::vector<double>, 3> face_sum_;
  std::vector<ShapeBound> shape_bounds_;
  // Where each grain was (and its shape) when its coverage was computed.
  struct Pose {
    int shape = -1;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  };
  std::vector<Pose> computed_at_;
  std::size_t recomputed_ = 0;
  double max_cell_sum_ = 0;
};

}  // namespace idem::coupling
