// Solid fraction by sub-cubes and the 8-corner rule, and the neighbour flood fill (paper §2.3,
// steps 1–3 after eq. 33). The header states the rules; this file says why it is built so.
#include "idem/coupling/solid_fraction.hpp"

#include <mpi.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "idem/core/error.hpp"
#include "idem/core/mpi_env.hpp"
#include "idem/core/strings.hpp"

namespace idem::coupling {

const config::Choices<CornerRule>& corner_rules() {
  static const config::Choices<CornerRule> table{
      {CornerRule::kCornerCount, "corner_count", "the paper's inside corners / 8"},
      {CornerRule::kLevelSetWeighted, "level_set_weighted", "Kempe & Froehlich"},
  };
  return table;
}

const char* corner_rule_name(CornerRule rule) { return corner_rules().name(rule).c_str(); }

CornerRule parse_corner_rule(const std::string& name, const std::string& where) {
  return corner_rules().parse(name, where);
}

const config::OptionTable<SolidFractionOptions>& SolidFractionOptions::options() {
  using config::Range;
  using O = SolidFractionOptions;
  static const config::OptionTable<O> table{
      {
          {"subdivisions", &O::subdivisions, {"", Range::closed(2, 64), "sub-cubes per cell edge (even)"}},
          config::choice("rule", &O::rule, corner_rules()),
          {"seed_from_nodes", &O::seed_from_nodes, {"", {}, "also start the flood fill from the surface nodes"}},
          {"reuse_tolerance", &O::reuse_tolerance,
           {"cells", Range::closed(0, 0.5), "a grain that moved less keeps its coverage (0: recompute every step)"}},
          {"skip_uniform_cells", &O::skip_uniform_cells,
           {"", {}, "take provably solid or empty cells as 1 or 0 without sub-cubes"}},
      },
      {
          {"subdivisions", [](const O& o) -> std::string {
             if (o.subdivisions % 2 == 0) return "";
             return cat("must be even (each half cell, so each MAC face's control volume, is whole sub-cubes), got ",
                        o.subdivisions);
           }},
      }};
  return table;
}

void SolidFractionOptions::check() const { options().check(*this, "coupling.solid_fraction"); }

namespace {

// Sub-lattice nodes held in one cache before the fill falls back to one cell at a time (8 bytes
// each for φ, 1 for a sign: at most 32 MiB).
constexpr std::size_t kMaxLatticeNodes = std::size_t(1) << 22;
// The uniform-cell test compares φ with a bound measured on float samples: a relative margin
// keeps rounding in the interpolation from ever turning a partial cell into a uniform one.
constexpr double kBoundMargin = 1.0 + 1e-6;
// The uniform-cell test on the samples around a cell (settled_by_samples) widens the box of the
// cell's corners in the body frame by this many level-set cells: far more than the rounding of
// the body coordinates of the nodes inside the cell (~1e-12 cells), so that every node lies in it.
constexpr double kRegionMargin = 1e-6;
// A sample below −kDeepMargin × (the shape's largest |φ|) is "deep": the trilinear interpolant of
// eight deep samples is negative through rounding too (the rounding of its three stages of
// interpolation stays below 1e-14 of the largest |φ| of the eight).
constexpr double kDeepMargin = 1e-9;

void check_grid(const cfd::Grid& g) {
  for (int a = 0; a < 3; ++a) {
    if (g.cells[a] < 1) throw ConfigError(cat("coupling: the fluid grid needs at least 1 cell along axis ", a, ", got ", g.cells[a]));
    if (!std::isfinite(g.lo[a]) || !std::isfinite(g.hi[a]) || !(g.hi[a] > g.lo[a]))
      throw ConfigError(cat("coupling: the fluid box along axis ", a, " must be finite with lo < hi, got [", g.lo[a], ", ",
                            g.hi[a], "] m"));
  }
}

// Where one grain is: the map from the lab frame to its body frame.
struct Placement {
  const levelset::Grid* phi = nullptr;
  Eigen::Matrix3d to_body = Eigen::Matrix3d::Identity();  // Rᵀ
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  long grain = -1;                                       // for messages; −1: not from a system
  const std::string* shape_name = nullptr;
};

std::string grain_label(const Placement& p) {
  std::string s = p.grain >= 0 ? cat("grain ", p.grain) : std::string("grain");
  if (p.shape_name && !p.shape_name->empty()) s += cat(" (shape '", *p.shape_name, "')");
  return s;
}

Placement place(const dem::Shape& shape, const dem::Grain& grain, long index) {
  Placement p;
  p.phi = &shape.phi;
  p.grain = index;
  p.shape_name = &shape.name;
  const Eigen::Vector4d q = grain.orientation.coeffs();
  if (!grain.position.allFinite() || !q.allFinite() || !(q.norm() > 0))
    throw NumericalError(cat("coupling: ", grain_label(p), " has a non-finite position (", grain.position.transpose(),
                             " m) or orientation (", q.transpose(), "): the DEM state blew up before the solid fraction"));
  if (shape.phi.empty()) throw ConfigError(cat("coupling: ", grain_label(p), " has a shape with no level set"));
  p.to_body = grain.orientation.normalized().toRotationMatrix().transpose();
  p.centre = grain.position;
  return p;
}

// φ on the sub-lattice of the fluid grid: node (g_x, g_y, g_z) sits at lo + (h/n)·g. Positions come
// from the global integer indices alone, so a value is the same bits whichever cell asks for it.
// With signs only (the corner-count rule, on samples already checked to be finite) the cache holds
// one byte per node (0: not yet evaluated, 1: φ ≥ 0, 2: φ < 0); otherwise φ itself.
class Lattice {
 public:
  Lattice(const Placement& p, const cfd::Grid& grid, int n, bool signs_only)
      : p_(p), n_(n), signs_only_(signs_only), lower_(p.phi->lower()), upper_(p.phi->upper()) {
    for (int a = 0; a < 3; ++a) {
      lo_[a] = grid.lo[a];
      sub_[a] = grid.spacing(a) / n;
    }
  }
  // Caches the nodes of the cells [first, first + count) (cell indices).
  void cover(const std::array<int, 3>& first, const std::array<int, 3>& count) {
    for (int a = 0; a < 3; ++a) {
      base_[a] = static_cast<long>(first[a]) * n_;
      dims_[a] = static_cast<long>(count[a]) * n_ + 1;
    }
    const auto size = static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]);
    if (signs_only_) signs_.assign(size, 0);
    else values_.assign(size, kUnset);
  }
  Eigen::Vector3d body(long gx, long gy, long gz) const {
    const Eigen::Vector3d x(lo_[0] + sub_[0] * gx, lo_[1] + sub_[1] * gy, lo_[2] + sub_[2] * gz);
    return p_.to_body * (x - p_.centre);
  }
  // The inside flags (1 where φ < 0, else 0) of the `count` nodes gx … gx + count − 1 of row
  // (gy, gz), into `inside`: from value() unless signs only. With signs only, a node in the level
  // set's box takes the sign of the contact's query (levelset::Grid::inside_query, here through
  // its inline halves locate_and_prefetch and interpolate: the same operations), whose coarse map
  // settles most outside points without interpolating; its sign is that of value() (the same
  // interpolation, and a cell whose corners are all ≥ 0 interpolates to ≥ 0). A node beyond the
  // box takes the sign of value(). in_box: the caller knows every node of the row to lie in the
  // level set's box (the test is then skipped: it would pass).
  void inside_row(long gx, long gy, long gz, int count, int* inside, bool in_box) {
    if (!signs_only_) {
      for (int m = 0; m < count; ++m) inside[m] = value(gx + m, gy, gz) < 0 ? 1 : 0;
      return;
    }
    std::uint8_t* s = &signs_[index(gx, gy, gz)];
    const double y = lo_[1] + sub_[1] * gy, z = lo_[2] + sub_[2] * gz;  // body()'s, once per row
    for (int m = 0; m < count; ++m) {
      if (!s[m]) {
        const Eigen::Vector3d b = p_.to_body * (Eigen::Vector3d(lo_[0] + sub_[0] * (gx + m), y, z) - p_.centre);
        bool in;
        // levelset::Grid::contains, without branches.
        if (in_box || ((b[0] >= lower_[0]) & (b[1] >= lower_[1]) & (b[2] >= lower_[2]) & (b[0] <= upper_[0]) &
                       (b[1] <= upper_[1]) & (b[2] <= upper_[2]))) {
          const levelset::Grid::Cell cell = p_.phi->locate_and_prefetch(b);
          double phi = 0;
          Eigen::Vector3d gradient;
          in = cell.offset >= 0 && p_.phi->interpolate(cell, phi, gradient);
        } else {
          in = checked_value(b, gx + m, gy, gz) < 0;
        }
        s[m] = in ? 2 : 1;
      }
      inside[m] = s[m] >> 1;
    }
  }
  // φ at a node (not with signs only).
  double value(long gx, long gy, long gz) {
    double& v = values_[index(gx, gy, gz)];
    if (std::isnan(v)) v = checked_value(body(gx, gy, gz), gx, gy, gz);
    return v;
  }

 private:
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  std::size_t index(long gx, long gy, long gz) const {
    return static_cast<std::size_t>(((gz - base_[2]) * dims_[1] + (gy - base_[1])) * dims_[0] + (gx - base_[0]));
  }
  double checked_value(const Eigen::Vector3d& b, long gx, long gy, long gz) const {
    const double v = p_.phi->value(b);
    if (!std::isfinite(v)) {
      const Eigen::Vector3d x(lo_[0] + sub_[0] * gx, lo_[1] + sub_[1] * gy, lo_[2] + sub_[2] * gz);
      throw NumericalError(cat("coupling: ", grain_label(p_), ": φ is ", v, " at (", x.transpose(),
                               ") m (not finite): its level set holds non-finite values"));
    }
    return v;
  }
  const Placement& p_;
  int n_;
  bool signs_only_;
  Eigen::Vector3d lower_, upper_;  // the level set's box
  std::array<double, 3> lo_{}, sub_{};
  std::array<long, 3> base_{}, dims_{};
  std::vector<double> values_;
  std::vector<std::uint8_t> signs_;
};

// Scratch of evaluate_cell, kept across the cells of one grain.
struct CellWork {
  std::vector<double> inside, magnitude, x, xy;
  // Corner count: one row of inside flags, and per node index along an axis the number of
  // sub-cubes of the whole cell (`all`), of its lower half (`lower`) and of its upper half
  // (`upper`) along that axis that have the node as a corner.
  std::vector<int> flags, all, lower, upper;
  void weights(int n) {
    if (static_cast<int>(all.size()) == n + 1) return;
    flags.assign(n + 1, 0);
    all.assign(n + 1, 0);
    lower.assign(n + 1, 0);
    upper.assign(n + 1, 0);
    for (int s = 0; s <= n; ++s)
      for (int c : {s - 1, s}) {
        if (c < 0 || c >= n) continue;
        ++all[s];
        ++(c < n / 2 ? lower : upper)[s];
      }
  }
};

// What the shortcut for provably uniform cells knows of a shape.
struct Uniform {
  double bound = -1;  // |L| (m of φ per m); < 0: no shortcut
  double deep = 0;    // m: kDeepMargin × the shape's largest |φ|
};

// Whether the level set's samples around a cell settle it, from the body coordinates of its eight
// corners: 0 (empty) when no sample of the level-set cells that the corners' box (widened by
// kRegionMargin) meets is negative; 1 (solid) when that box lies in the level set's box and every
// such sample is below −deep; −1 otherwise. Every node of the cell lies in the widened box, so the
// query at it interpolates in one of those level-set cells (at the nearest point of the box, for
// value() beyond it). Empty: a cell with no negative corner interpolates to ≥ 0 (its bit in the
// coarse map is clear for inside_query, and value() adds a distance ≥ 0 beyond the box), so every
// node counts as outside, by either rule. Solid: eight deep corners interpolate to < 0, so every
// node counts as inside, the corner count is 8 everywhere and the weighted rule's Σ max(−φ, 0) and
// Σ |φ| are the same sums: both give exactly 1, and 0.5 for each half, as the sub-cubes would.
// `within`: whether the widened box lies in the level set's box (then so does every node).
int settled_by_samples(const levelset::Grid& phi, const Eigen::Vector3d (&corners)[8], double deep, bool& within) {
  const auto& d = phi.dims();
  const double inv = 1.0 / phi.spacing();
  int first[3], last[3];
  within = true;
  for (int a = 0; a < 3; ++a) {
    double lo = corners[0][a], hi = lo;
    for (int c = 1; c < 8; ++c) {
      lo = std::min(lo, corners[c][a]);
      hi = std::max(hi, corners[c][a]);
    }
    const double glo = (lo - phi.origin()[a]) * inv - kRegionMargin, ghi = (hi - phi.origin()[a]) * inv + kRegionMargin;
    within = within && glo >= 0 && ghi <= d[a] - 1;
    // The level-set cells as levelset::Grid locates a point: clamped into 0 … d − 2.
    const double top = d[a] - 2;
    first[a] = static_cast<int>(std::clamp(std::floor(glo), 0.0, top));
    last[a] = static_cast<int>(std::clamp(std::floor(ghi), 0.0, top)) + 1;  // their last node
  }
  const float* v = phi.values().data();
  const std::size_t sy = static_cast<std::size_t>(d[0]), sz = sy * d[1];
  bool negative = false, shallow = !within;
  for (int k = first[2]; k <= last[2]; ++k)
    for (int j = first[1]; j <= last[1]; ++j) {
      const float* row = v + k * sz + j * sy;
      for (int i = first[0]; i <= last[0]; ++i) {
        const double sample = row[i];
        negative = negative || sample < 0;
        shallow = shallow || !(sample < -deep);
        if (negative && shallow) return -1;
      }
    }
  return negative ? 1 : 0;
}

// The fraction of cell c, with the shortcut for provably uniform cells when u.bound ≥ 0.
CellFraction evaluate_cell(const cfd::Grid& grid, const SolidFractionOptions& o, const Placement& p, Lattice& lattice,
                           const std::array<int, 3>& c, const Uniform& u, CellWork& work) {
  const int n = o.subdivisions, half = n / 2;
  const long x0 = static_cast<long>(c[0]) * n, y0 = static_cast<long>(c[1]) * n, z0 = static_cast<long>(c[2]) * n;
  CellFraction out;
  out.cell = c;
  bool nodes_in_box = false;  // every node of the cell lies in the level set's box (known)
  if (u.bound >= 0) {
    bool in_box = true;
    const Eigen::Vector3d lo = p.phi->lower(), hi = p.phi->upper();
    Eigen::Vector3d corners[8];
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d& b = corners[corner] =
          lattice.body(x0 + (corner & 1) * n, y0 + ((corner >> 1) & 1) * n, z0 + ((corner >> 2) & 1) * n);
      in_box = in_box && (b.array() >= lo.array()).all() && (b.array() <= hi.array()).all();
    }
    if (in_box) {
      const auto h = grid.spacing();
      const double reach = kBoundMargin * u.bound * 0.5 * std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
      // φ itself (the lattice may hold signs only); the corners lie in the box, so the centre does.
      const double centre = p.phi->value(lattice.body(x0 + half, y0 + half, z0 + half));
      if (centre >= reach) return out;  // φ ≥ 0 in the whole cell: empty
      if (centre < -reach) {            // φ < 0 in the whole cell: solid
        out.fraction = 1.0;
        for (auto& hh : out.half) hh = {0.5, 0.5};
        return out;
      }
    }
    const int settled = settled_by_samples(*p.phi, corners, u.deep, nodes_in_box);
    if (settled == 0) return out;
    if (settled == 1) {
      out.fraction = 1.0;
      for (auto& hh : out.half) hh = {0.5, 0.5};
      return out;
    }
  }
  const int m = n + 1;
  if (o.rule == CornerRule::kCornerCount) {
    // A sub-cube's fraction is (inside corners)/8, so every sum below is a whole number of
    // corners: counted as integers, node by node with the number of sub-cubes (of the cell, of
    // each half) that share the node, the totals are exactly the double sums over sub-cubes.
    work.weights(n);
    long total = 0, halves[3][2] = {{0, 0}, {0, 0}, {0, 0}};
    const int* w = work.all.data();
    const int* lower = work.lower.data();
    const int* upper = work.upper.data();
    for (int r = 0; r < m; ++r)
      for (int q = 0; q < m; ++q) {
        lattice.inside_row(x0, y0 + q, z0 + r, m, work.flags.data(), nodes_in_box);
        long row = 0, row_lower = 0, row_upper = 0;
        for (int s = 0; s < m; ++s) {
          const int f = work.flags[s];
          row += f * w[s];
          row_lower += f * lower[s];
          row_upper += f * upper[s];
        }
        const long wqr = static_cast<long>(w[q]) * w[r];
        total += wqr * row;
        halves[0][0] += wqr * row_lower;
        halves[0][1] += wqr * row_upper;
        halves[1][0] += static_cast<long>(lower[q]) * w[r] * row;
        halves[1][1] += static_cast<long>(upper[q]) * w[r] * row;
        halves[2][0] += static_cast<long>(w[q]) * lower[r] * row;
        halves[2][1] += static_cast<long>(w[q]) * upper[r] * row;
      }
    // Divisions, not products with 1/n³, so that a full cell gives exactly 1 and its halves 0.5.
    const double norm = 8.0 * n * n * n;
    out.fraction = std::min(1.0, static_cast<double>(total) / norm);
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) out.half[a][side] = std::min(0.5, static_cast<double>(halves[a][side]) / norm);
    return out;
  }
  // Level-set weighted: the corners into `work`, then each sub-cube's sums over its eight
  // corners, separably (pairs along x, then y, then z).
  work.inside.resize(static_cast<std::size_t>(m) * m * m);
  work.magnitude.resize(work.inside.size());
  for (int r = 0; r < m; ++r)
    for (int q = 0; q < m; ++q)
      for (int s = 0; s < m; ++s) {
        const double v = lattice.value(x0 + s, y0 + q, z0 + r);
        const std::size_t i = (static_cast<std::size_t>(r) * m + q) * m + s;
        work.inside[i] = v < 0 ? -v : 0.0;
        work.magnitude[i] = std::fabs(v);
      }
  auto sum_corners = [&](std::vector<double>& v, std::vector<double>& x, std::vector<double>& xy) {
    x.resize(static_cast<std::size_t>(m) * m * n);
    xy.resize(static_cast<std::size_t>(m) * n * n);
    for (int r = 0; r < m; ++r)
      for (int q = 0; q < m; ++q)
        for (int s = 0; s < n; ++s) {
          const std::size_t i = (static_cast<std::size_t>(r) * m + q) * m + s;
          x[(static_cast<std::size_t>(r) * m + q) * n + s] = v[i] + v[i + 1];
        }
    for (int r = 0; r < m; ++r)
      for (int q = 0; q < n; ++q)
        for (int s = 0; s < n; ++s) {
          const std::size_t i = (static_cast<std::size_t>(r) * m + q) * n + s;
          xy[(static_cast<std::size_t>(r) * n + q) * n + s] = x[i] + x[i + n];
        }
    // Back into v, now indexed [r][q][s] over sub-cubes (n³ < m³ entries).
    for (int r = 0; r < n; ++r)
      for (int q = 0; q < n; ++q)
        for (int s = 0; s < n; ++s) {
          const std::size_t i = (static_cast<std::size_t>(r) * n + q) * n + s;
          v[i] = xy[i] + xy[i + static_cast<std::size_t>(n) * n];
        }
  };
  sum_corners(work.inside, work.x, work.xy);
  sum_corners(work.magnitude, work.x, work.xy);
  double total = 0;
  double halves[3][2] = {{0, 0}, {0, 0}, {0, 0}};
  for (int r = 0; r < n; ++r)
    for (int q = 0; q < n; ++q)
      for (int s = 0; s < n; ++s) {
        const std::size_t i = (static_cast<std::size_t>(r) * n + q) * n + s;
        const double f = work.magnitude[i] > 0 ? work.inside[i] / work.magnitude[i] : 0.0;
        total += f;
        halves[0][s >= half] += f;
        halves[1][q >= half] += f;
        halves[2][r >= half] += f;
      }
  const double norm = 1.0 * n * n * n;
  out.fraction = std::min(1.0, total / norm);
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) out.half[a][side] = std::min(0.5, halves[a][side] / norm);
  return out;
}

// |L| of a shape's samples: per body axis the largest |Δφ| between neighbouring nodes over the
// spacing, combined as a vector norm (the bound on |∇φ| of the trilinear interpolant); and the
// largest |φ| of the samples, into `largest`.
double gradient_bound(const dem::Shape& shape, double& largest) {
  const levelset::Grid& g = shape.phi;
  const auto d = g.dims();
  double l[3] = {0, 0, 0};
  largest = 0;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        const double v = g.at(i, j, k);
        if (!std::isfinite(v))
          throw NumericalError(cat("coupling: shape '", shape.name, "': φ is ", v, " at node (", i, ", ", j, ", ", k,
                                   ") of its level set (not finite)"));
        largest = std::max(largest, std::fabs(v));
        if (i + 1 < d[0]) l[0] = std::max(l[0], std::fabs(g.at(i + 1, j, k) - v));
        if (j + 1 < d[1]) l[1] = std::max(l[1], std::fabs(g.at(i, j + 1, k) - v));
        if (k + 1 < d[2]) l[2] = std::max(l[2], std::fabs(g.at(i, j, k + 1) - v));
      }
  return std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]) / g.spacing();
}

// A hash of 64 samples spread over the level set: with its storage address, size, spacing and
// origin it tells a shape already measured from one that merely reuses freed storage.
std::uint64_t fingerprint(const levelset::Grid& g) {
  const auto& v = g.values();
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  const std::size_t step = std::max<std::size_t>(1, v.size() / 64);
  for (std::size_t m = 0; m < v.size(); m += step) {
    std::uint32_t bits;
    std::memcpy(&bits, &v[m], sizeof bits);
    h = (h ^ bits) * 1099511628211ull;
  }
  return h;
}

// Index of the cell holding coordinate x along axis a (x within the box).
int cell_of(const cfd::Grid& grid, int a, double x) {
  const double t = std::floor((x - grid.lo[a]) / grid.spacing(a));
  return static_cast<int>(std::clamp(t, 0.0, static_cast<double>(grid.cells[a] - 1)));
}

GrainCoverage fill_grain(const cfd::Grid& grid, const SolidFractionOptions& o, const dem::Shape& shape,
                         const Placement& p, const Uniform& uniform) {
  GrainCoverage out;
  const Eigen::Vector3d& c = p.centre;
  for (int a = 0; a < 3; ++a)
    if (!(c[a] >= grid.lo[a] && c[a] <= grid.hi[a]))
      throw NumericalError(cat("coupling: ", grain_label(p), " has its centre of mass at (", c.transpose(),
                               ") m, outside the fluid box [", grid.lo[0], ", ", grid.hi[0], "] x [", grid.lo[1], ", ",
                               grid.hi[1], "] x [", grid.lo[2], ", ", grid.hi[2],
                               "] m: it escaped through a wall (time step too large for the contact stiffness?)"));
  // The cells the bounding sphere can reach (`ball`), and one cell more on every side (`box`).
  const double radius = shape.bounding_radius();
  std::array<int, 3> ball_lo{}, ball_hi{}, box_lo{}, count{};
  for (int a = 0; a < 3; ++a) {
    const double h = grid.spacing(a), big = grid.cells[a] + 2.0;
    ball_lo[a] = static_cast<int>(std::clamp(std::floor((c[a] - radius - grid.lo[a]) / h), -2.0, big));
    ball_hi[a] = static_cast<int>(std::clamp(std::floor((c[a] + radius - grid.lo[a]) / h), -2.0, big));
    box_lo[a] = std::max(0, ball_lo[a] - 1);
    const int box_hi = std::min(grid.cells[a] - 1, ball_hi[a] + 1);
    count[a] = box_hi - box_lo[a] + 1;
  }
  auto local = [&](const std::array<int, 3>& q) {
    return (static_cast<std::size_t>(q[2] - box_lo[2]) * count[1] + (q[1] - box_lo[1])) * count[0] + (q[0] - box_lo[0]);
  };
  auto in_box = [&](const std::array<int, 3>& q) {
    for (int a = 0; a < 3; ++a)
      if (q[a] < box_lo[a] || q[a] >= box_lo[a] + count[a]) return false;
    return true;
  };
  const int n = o.subdivisions;
  Lattice lattice(p, grid, n, o.rule == CornerRule::kCornerCount);
  const std::size_t nodes = static_cast<std::size_t>(count[0] * n + 1) * (count[1] * n + 1) * (count[2] * n + 1);
  const bool shared = nodes <= kMaxLatticeNodes;
  if (shared) lattice.cover(box_lo, count);

  std::vector<std::uint8_t> seen(static_cast<std::size_t>(count[0]) * count[1] * count[2], 0);
  std::vector<std::array<int, 3>> stack;
  auto push = [&](const std::array<int, 3>& q) {
    if (!in_box(q)) return;
    std::uint8_t& s = seen[local(q)];
    if (s) return;
    s = 1;
    stack.push_back(q);
  };
  push({cell_of(grid, 0, c[0]), cell_of(grid, 1, c[1]), cell_of(grid, 2, c[2])});
  if (o.seed_from_nodes) {
    const Eigen::Matrix3d to_lab = p.to_body.transpose();
    for (const Eigen::Vector3d& node : shape.nodes) {
      const Eigen::Vector3d x = c + to_lab * node;
      bool inside = true;
      for (int a = 0; a < 3; ++a) inside = inside && x[a] >= grid.lo[a] && x[a] <= grid.hi[a];
      if (inside) push({cell_of(grid, 0, x[0]), cell_of(grid, 1, x[1]), cell_of(grid, 2, x[2])});
    }
  }
  // Whether cell q lies wholly beyond the bounding sphere.
  auto beyond = [&](const std::array<int, 3>& q) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double lo = grid.lo[a] + q[a] * grid.spacing(a), hi = lo + grid.spacing(a);
      const double d = std::max({lo - c[a], 0.0, c[a] - hi});
      d2 += d * d;
    }
    return d2 > radius * radius;
  };
  const double volume = grid.cell_volume();
  CellWork work;
  while (!stack.empty()) {
    const std::array<int, 3> q = stack.back();
    stack.pop_back();
    ++out.examined;
    if (o.record_examined) out.examined_cells.push_back(q);
    if (o.skip_uniform_cells && beyond(q)) continue;  // no solid lies beyond the bounding sphere
    if (!shared) lattice.cover(q, {1, 1, 1});
    CellFraction f = evaluate_cell(grid, o, p, lattice, q, uniform, work);
    if (!(f.fraction > 0)) continue;
    for (int a = 0; a < 3; ++a)
      if (q[a] < ball_lo[a] || q[a] > ball_hi[a])
        throw NumericalError(cat("coupling: ", grain_label(p), " has solid in fluid cell (", q[0], ", ", q[1], ", ", q[2],
                                 "), beyond its bounding radius ", radius,
                                 " m: the shape's level set and its surface nodes disagree"));
    out.volume += f.fraction * volume;
    out.cells.push_back(f);
    for (int a = 0; a < 3; ++a)
      for (int step : {-1, 1}) {
        std::array<int, 3> nb = q;
        nb[a] += step;
        push(nb);
      }
  }
  const auto linear = [&](const std::array<int, 3>& q) {
    return (static_cast<std::size_t>(q[2]) * grid.cells[1] + q[1]) * grid.cells[0] + q[0];
  };
  std::sort(out.cells.begin(), out.cells.end(),
            [&](const CellFraction& x, const CellFraction& y) { return linear(x.cell) < linear(y.cell); });

  // Faces: each cell's lower half along a lies on face index c[a], its upper half on c[a] + 1.
  // Summed on the local box's faces, then read out in (axis, k, j, i) order.
  for (int a = 0; a < 3; ++a) {
    std::array<int, 3> dims = count;
    dims[a] += 1;
    std::vector<double> sum(static_cast<std::size_t>(dims[0]) * dims[1] * dims[2], 0.0);
    auto at = [&](const std::array<int, 3>& f) -> double& {
      return sum[(static_cast<std::size_t>(f[2] - box_lo[2]) * dims[1] + (f[1] - box_lo[1])) * dims[0] + (f[0] - box_lo[0])];
    };
    for (const CellFraction& f : out.cells) {
      std::array<int, 3> face = f.cell;
      at(face) += f.half[a][0];
      face[a] += 1;
      at(face) += f.half[a][1];
    }
    for (int k = 0; k < dims[2]; ++k)
      for (int j = 0; j < dims[1]; ++j)
        for (int i = 0; i < dims[0]; ++i) {
          FaceFraction face;
          face.axis = a;
          face.face = {box_lo[0] + i, box_lo[1] + j, box_lo[2] + k};
          face.fraction = std::min(1.0, at(face.face));
          if (face.face[a] == 0 || face.face[a] == grid.cells[a] || !(face.fraction > 0)) continue;
          out.faces.push_back(face);
        }
  }
  return out;
}

}  // namespace

CellFraction cell_solid_fraction(const dem::Shape& shape, const dem::Grain& grain, const cfd::Grid& grid,
                                 const std::array<int, 3>& cell, const SolidFractionOptions& options) {
  check_grid(grid);
  options.check();
  for (int a = 0; a < 3; ++a)
    if (cell[a] < 0 || cell[a] >= grid.cells[a])
      throw ConfigError(cat("coupling: cell (", cell[0], ", ", cell[1], ", ", cell[2], ") is outside the fluid grid of ",
                            grid.cells[0], " x ", grid.cells[1], " x ", grid.cells[2], " cells"));
  const Placement p = place(shape, grain, -1);
  Lattice lattice(p, grid, options.subdivisions, false);
  lattice.cover(cell, {1, 1, 1});
  CellWork work;
  return evaluate_cell(grid, options, p, lattice, cell, Uniform{}, work);
}

SolidCoverage::SolidCoverage(const cfd::Grid& grid, SolidFractionOptions options)
    : grid_(grid), options_(options) {
  check_grid(grid_);
  options_.check();
  cell_sum_.assign(grid_.cell_count(), 0.0);
  cell_fraction_.assign(grid_.cell_count(), 0.0);
  for (int a = 0; a < 3; ++a) {
    std::array<std::size_t, 3> f{static_cast<std::size_t>(grid_.cells[0]), static_cast<std::size_t>(grid_.cells[1]),
                                 static_cast<std::size_t>(grid_.cells[2])};
    f[a] += 1;
    face_sum_[a].assign(f[0] * f[1] * f[2], 0.0);
  }
}

void SolidCoverage::gather_shared(const std::vector<std::size_t>& todo, int rank, int ranks) {
  // Each coverage as doubles (the indices are small integers, exact): g, volume, examined, the
  // cell and face counts, then per cell i, j, k, fraction, half[3][2] and per face axis, i, j, k,
  // fraction.
  std::vector<double> out;
  for (std::size_t q = rank; q < todo.size(); q += ranks) {
    const GrainCoverage& c = grains_[todo[q]];
    out.insert(out.end(), {double(todo[q]), c.volume, double(c.examined), double(c.cells.size()), double(c.faces.size())});
    for (const CellFraction& f : c.cells) {
      out.insert(out.end(), {double(f.cell[0]), double(f.cell[1]), double(f.cell[2]), f.fraction});
      for (int a = 0; a < 3; ++a) out.insert(out.end(), {f.half[a][0], f.half[a][1]});
    }
    for (const FaceFraction& f : c.faces)
      out.insert(out.end(), {double(f.axis), double(f.face[0]), double(f.face[1]), double(f.face[2]), f.fraction});
  }
  const std::vector<double> all = mpi::gather_ranks(out, true);
  for (std::size_t at = 0; at < all.size();) {
    const std::size_t g = static_cast<std::size_t>(all[at]);
    GrainCoverage& c = grains_[g];
    c = GrainCoverage{};
    c.volume = all[at + 1];
    c.examined = static_cast<std::size_t>(all[at + 2]);
    const std::size_t cells = static_cast<std::size_t>(all[at + 3]), faces = static_cast<std::size_t>(all[at + 4]);
    at += 5;
    c.cells.resize(cells);
    for (CellFraction& f : c.cells) {
      f.cell = {int(all[at]), int(all[at + 1]), int(all[at + 2])};
      f.fraction = all[at + 3];
      for (int a = 0; a < 3; ++a) f.half[a] = {all[at + 4 + 2 * a], all[at + 5 + 2 * a]};
      at += 10;
    }
    c.faces.resize(faces);
    for (FaceFraction& f : c.faces) {
      f.axis = int(all[at]);
      f.face = {int(all[at + 1]), int(all[at + 2]), int(all[at + 3])};
      f.fraction = all[at + 4];
      at += 5;
    }
  }
}

void SolidCoverage::update(const dem::System& system) {
  const std::size_t count = system.grains.size();
  for (std::size_t g = 0; g < count; ++g) {
    const int s = system.grains[g].shape;
    if (s < 0 || static_cast<std::size_t>(s) >= system.shapes.size())
      throw ConfigError(cat("coupling: grain ", g, " refers to shape ", s, " of ", system.shapes.size()));
  }
  // The per-shape gradient bound, measured once per set of samples; the same pass checks that
  // every sample is finite (the corner-count fill reads signs only, which would not show a NaN).
  {
    shape_bounds_.resize(system.shapes.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, system.shapes.size(), 1), [&](const auto& r) {
      for (std::size_t s = r.begin(); s != r.end(); ++s) {
        const levelset::Grid& phi = system.shapes[s].phi;
        ShapeBound& b = shape_bounds_[s];
        if (phi.empty()) continue;  // place() reports it for the grain that uses it
        const std::uint64_t print = fingerprint(phi);
        if (b.data == phi.values().data() && b.size == phi.values().size() && b.spacing == phi.spacing() &&
            b.origin == phi.origin() && b.fingerprint == print)
          continue;
        double largest = 0;
        b.gradient_bound = gradient_bound(system.shapes[s], largest);
        b.deep = kDeepMargin * largest;
        b.data = phi.values().data();
        b.size = phi.values().size();
        b.spacing = phi.spacing();
        b.origin = phi.origin();
        b.fingerprint = print;
      }
    });
  }

  // Forget the previous coverage where it was, and only there.
  for (const GrainCoverage& old : grains_) {
    for (const CellFraction& f : old.cells) {
      const std::size_t m = cell_index(f.cell[0], f.cell[1], f.cell[2]);
      cell_sum_[m] = 0;
      cell_fraction_[m] = 0;
    }
    for (const FaceFraction& f : old.faces) face_sum_[f.axis][face_index(f.axis, f.face[0], f.face[1], f.face[2])] = 0;
  }
  // Which grains moved enough to need their coverage again (all of them when the grain count or
  // a shape changed).
  const double h = std::min({grid_.spacing(0), grid_.spacing(1), grid_.spacing(2)});
  const bool same_grains = computed_at_.size() == count && grains_.size() == count;
  std::vector<char> redo(count, 1);
  for (std::size_t g = 0; g < count && same_grains && options_.reuse_tolerance > 0; ++g) {
    const dem::Grain& grain = system.grains[g];
    const Pose& was = computed_at_[g];
    if (was.shape != grain.shape || !grain.position.allFinite() || !grain.orientation.coeffs().allFinite()) continue;
    const double turn = Eigen::AngleAxisd((grain.orientation * was.orientation.conjugate()).normalized()).angle();
    const double moved = (grain.position - was.position).norm() + turn * system.shapes[grain.shape].bounding_radius();
    redo[g] = moved > options_.reuse_tolerance * h;
  }
  if (!same_grains) {
    grains_.assign(count, GrainCoverage{});
    computed_at_.assign(count, Pose{});
  }
  // Shared: this rank computes every ranks-th grain of those to redo, then all are gathered.
  int rank = 0, ranks = 1;
  if (shared_) {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  }
  std::vector<std::size_t> todo;
  for (std::size_t g = 0; g < count; ++g)
    if (redo[g]) todo.push_back(g);
  std::vector<char> mine(count, 0);
  for (std::size_t q = 0; q < todo.size(); ++q) mine[todo[q]] = static_cast<int>(q % ranks) == rank;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1), [&](const auto& r) {
    for (std::size_t g = r.begin(); g != r.end(); ++g) {
      if (!mine[g]) continue;
      const dem::Grain& grain = system.grains[g];
      const dem::Shape& shape = system.shapes[grain.shape];
      const Placement p = place(shape, grain, static_cast<long>(g));
      Uniform uniform;
      if (options_.skip_uniform_cells)
        uniform = Uniform{shape_bounds_[grain.shape].gradient_bound, shape_bounds_[grain.shape].deep};
      grains_[g] = fill_grain(grid_, options_, shape, p, uniform);
      computed_at_[g] = Pose{grain.shape, grain.position, grain.orientation};
    }
  });
  if (ranks > 1) {
    gather_shared(todo, rank, ranks);
    for (std::size_t g : todo) {
      const dem::Grain& grain = system.grains[g];
      computed_at_[g] = Pose{grain.shape, grain.position, grain.orientation};
    }
  }
  recomputed_ = static_cast<std::size_t>(std::count(redo.begin(), redo.end(), 1));
  // Sums in grain order, so the bits do not depend on the thread count.
  max_cell_sum_ = 0;
  for (const GrainCoverage& cov : grains_) {
    for (const CellFraction& f : cov.cells) cell_sum_[cell_index(f.cell[0], f.cell[1], f.cell[2])] += f.fraction;
    for (const FaceFraction& f : cov.faces)
      face_sum_[f.axis][face_index(f.axis, f.face[0], f.face[1], f.face[2])] += f.fraction;
  }
  for (const GrainCoverage& cov : grains_)
    for (const CellFraction& f : cov.cells) {
      const std::size_t m = cell_index(f.cell[0], f.cell[1], f.cell[2]);
      cell_fraction_[m] = std::min(1.0, cell_sum_[m]);
      max_cell_sum_ = std::max(max_cell_sum_, cell_sum_[m]);
    }
}

}  // namespace idem::coupling
