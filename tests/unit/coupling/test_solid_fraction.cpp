// The solid fraction of fluid cells from a grain's level set (paper §2.3, the sub-cube 8-corner
// rule and the neighbour flood fill after eq. 33) against closed-form volumes (sphere
// 4/3 π R³, ellipsoid 4/3 π abc) and against a brute-force evaluation of every cell of the grid.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>

#include "coupling_shapes.hpp"
#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/coupling/solid_fraction.hpp"

using namespace idem;
using namespace idem::coupling;
using idem::test::kPi;

namespace {

constexpr double kDiameter = 1e-3;  // m
constexpr double kRadius = 0.5 * kDiameter;
const double kSphereVolume = 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius;

// A cubic fluid box of `size` with `per_diameter` cells across 1 mm.
cfd::Grid box(int per_diameter, double size = 3 * kDiameter) {
  cfd::Grid g;
  const int n = static_cast<int>(std::lround(per_diameter * size / kDiameter));
  g.cells = {n, n, n};
  g.lo = {0, 0, 0};
  g.hi = {size, size, size};
  return g;
}

// The exact sphere SDF sampled at R/96. Trilinear interpolation of a convex distance moves the
// zero level inwards: the level set's own volume error is about −5e-5 (measured against finer
// samplings), a third of the smallest fluid error asserted below.
const dem::Shape& fine_sphere() {
  static const dem::Shape s = test::sphere(kRadius, 400, 96);
  return s;
}

// Quasi-random placements of the grain's centre relative to the fluid lattice.
std::vector<Eigen::Vector3d> offsets(int count) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector3d> out;
  for (int p = 0; p < count; ++p) out.emplace_back(u(rng), u(rng), u(rng));
  return out;
}

// Mean |relative volume error| of the sphere over 8 placements in the cell at the box centre.
double mean_sphere_error(int per_diameter, CornerRule rule) {
  const cfd::Grid g = box(per_diameter);
  SolidFractionOptions o;
  o.rule = rule;
  SolidCoverage cov(g, o);
  double sum = 0;
  const auto offs = offsets(8);
  for (const Eigen::Vector3d& off : offs) {
    const Eigen::Vector3d c = Eigen::Vector3d::Constant(1.5 * kDiameter) + g.spacing(0) * off;
    cov.update(test::one_grain(fine_sphere(), c));
    sum += std::abs(cov.grain(0).volume / kSphereVolume - 1);
    // The dense total field carries the same solid.
    double total = 0;
    for (double f : cov.cell_fractions()) total += f;
    EXPECT_NEAR(total * g.cell_volume(), cov.grain(0).volume, 1e-12 * kSphereVolume);
  }
  return sum / offs.size();
}

// Every cell of the grid evaluated on its own (cell_solid_fraction), keyed by linear index.
std::map<std::size_t, CellFraction> brute_force(const dem::System& sys, const cfd::Grid& g, const SolidFractionOptions& o) {
  std::map<std::size_t, CellFraction> out;
  for (int k = 0; k < g.cells[2]; ++k)
    for (int j = 0; j < g.cells[1]; ++j)
      for (int i = 0; i < g.cells[0]; ++i) {
        const CellFraction f = cell_solid_fraction(sys.shapes[0], sys.grains[0], g, {i, j, k}, o);
        if (f.fraction > 0) out[(static_cast<std::size_t>(k) * g.cells[1] + j) * g.cells[0] + i] = f;
      }
  return out;
}

// Distance (m) from x to the box of cell c.
double distance_to_cell(const cfd::Grid& g, const std::array<int, 3>& c, const Eigen::Vector3d& x) {
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double lo = g.lo[a] + c[a] * g.spacing(a), hi = lo + g.spacing(a);
    const double d = std::max({lo - x[a], 0.0, x[a] - hi});
    d2 += d * d;
  }
  return std::sqrt(d2);
}

dem::Shape peanut(double r, double sep, double h) {
  // Two spheres of radius r, centres ±sep/2 on body x: the union's SDF is the min (exact outside,
  // a lower bound on the depth inside the overlap); centre of mass at the origin by symmetry.
  dem::Shape s;
  s.name = "peanut";
  const Eigen::Vector3d e(sep / 2 + r + 3 * h, r + 3 * h, r + 3 * h);
  const Eigen::Vector3d a(sep / 2, 0, 0);
  s.phi = test::sample_grid(-e, e, h, [&](const Eigen::Vector3d& p) {
    return std::min((p - a).norm(), (p + a).norm()) - r;
  });
  for (int side : {-1, 1})
    for (int i = 0; i < 200; ++i) {
      const double z = -1.0 + 2.0 * (i + 0.5) / 200, rho = std::sqrt(1 - z * z), phi = 2.399963 * i;
      const Eigen::Vector3d p = side * a + r * Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), z);
      if ((p + side * a).norm() >= r - 1e-12) s.nodes.push_back(p);  // drop nodes inside the other lobe
    }
  const double cap = kPi * (r - sep / 2) * (r - sep / 2) * (2 * r + sep / 2) / 3;  // lens half
  s.volume = 2 * (4.0 / 3.0 * kPi * r * r * r) - 2 * cap;
  s.inertia_per_density = Eigen::Vector3d(0.4, 0.6, 0.6) * s.volume * r * r;  // not used here
  s.equivalent_diameter = std::cbrt(6 * s.volume / kPi);
  s.finalize();
  return s;
}

Eigen::Quaterniond turned() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())) *
         Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
}

}  // namespace

// (a) Σ_cells fraction · V_cell → 4/3 π R³ as the fluid cells per diameter go 4, 8, 16 (n = 4
// sub-cubes per cell edge: 16, 32, 64 sub-cubes per diameter), mean |error| over 8 placements
// relative to the lattice (one placement alone fluctuates, as lattice-point counting does).
// Measured (corner count): 2.6e-3, 5.9e-4, 1.6e-4, observed order 2.1 and 1.9; (level-set
// weighted): 5.2e-3, 1.3e-3, 3.7e-4, order 2.0 and 1.8. Bounds: 1.5× the measured errors, and an
// order above 1.5 between successive resolutions, which a first-order defect (a lost or doubled
// layer of sub-cubes on cell boundaries, wrong half weights) could not reach.
TEST(SolidFraction, SphereVolumeConvergesAtSecondOrder) {
  struct Case {
    CornerRule rule;
    double bound[3];
  };
  for (const Case& c : {Case{CornerRule::kCornerCount, {4e-3, 9e-4, 2.5e-4}},
                        Case{CornerRule::kLevelSetWeighted, {8e-3, 2e-3, 5.5e-4}}}) {
    SCOPED_TRACE(corner_rule_name(c.rule));
    const int res[3] = {4, 8, 16};
    double e[3];
    for (int r = 0; r < 3; ++r) {
      e[r] = mean_sphere_error(res[r], c.rule);
      EXPECT_LT(e[r], c.bound[r]) << res[r] << " cells per diameter";
    }
    const double order1 = std::log2(e[0] / e[1]), order2 = std::log2(e[1] / e[2]);
    std::printf("[ figures  ] %-18s cells/d 4: %.3e  8: %.3e  16: %.3e  observed order %.2f, %.2f\n",
                corner_rule_name(c.rule), e[0], e[1], e[2], order1, order2);
    EXPECT_GT(order1, 1.5);
    EXPECT_GT(order2, 1.5);
  }
}

// (b) Fractions lie in [0, 1], their halves add up, and the flood fill examines only cells within
// the bounding sphere plus one cell (distance from the centre to the cell's box ≤ R_b + h: a
// cell with solid meets the bounding sphere, and its six neighbours lie one cell further), and
// finds exactly the cells that a brute-force evaluation of the whole grid finds, with the same
// fractions to the bit (same lattice points, and the uniform-cell shortcut is exact). Shapes: a
// turned sphere, a turned peanut (non-convex), a turned torus (centre of mass outside the solid:
// only the surface-node seeds find it).
TEST(SolidFraction, FloodFillFindsEveryCellAndStaysNearTheGrain) {
  const cfd::Grid g = box(8);
  const double h = g.spacing(0);
  const Eigen::Vector3d centre = Eigen::Vector3d::Constant(1.5 * kDiameter) + h * Eigen::Vector3d(0.31, 0.77, 0.12);
  std::vector<dem::Shape> shapes = {test::sphere(kRadius, 200, 16), peanut(0.3e-3, 0.35e-3, 0.02e-3),
                                    test::torus(0.45e-3, 0.18e-3, 0.02e-3)};
  for (CornerRule rule : {CornerRule::kCornerCount, CornerRule::kLevelSetWeighted})
    for (const dem::Shape& shape : shapes) {
      SCOPED_TRACE(cat(shape.name, ", ", corner_rule_name(rule)));
      const dem::System sys = test::one_grain(shape, centre, turned());
      SolidFractionOptions o;
      o.rule = rule;
      o.record_examined = true;
      SolidCoverage cov(g, o);
      cov.update(sys);
      const GrainCoverage& gc = cov.grain(0);
      const double rb = shape.bounding_radius();
      ASSERT_EQ(gc.examined, gc.examined_cells.size());
      for (const auto& c : gc.examined_cells) EXPECT_LE(distance_to_cell(g, c, centre), rb + h);
      for (const CellFraction& f : gc.cells) {
        EXPECT_GT(f.fraction, 0.0);
        EXPECT_LE(f.fraction, 1.0);
        EXPECT_LE(distance_to_cell(g, f.cell, centre), rb);
        for (int a = 0; a < 3; ++a) {
          EXPECT_GE(f.half[a][0], 0.0);
          EXPECT_LE(f.half[a][1], 0.5);
          EXPECT_NEAR(f.half[a][0] + f.half[a][1], f.fraction, 1e-15);
        }
      }
      for (const FaceFraction& f : gc.faces) {
        EXPECT_GT(f.fraction, 0.0);
        EXPECT_LE(f.fraction, 1.0);
      }
      const auto reference = brute_force(sys, g, o);
      ASSERT_EQ(gc.cells.size(), reference.size());
      for (const CellFraction& f : gc.cells) {
        const std::size_t m = (static_cast<std::size_t>(f.cell[2]) * g.cells[1] + f.cell[1]) * g.cells[0] + f.cell[0];
        const auto it = reference.find(m);
        ASSERT_NE(it, reference.end());
        EXPECT_EQ(f.fraction, it->second.fraction);
      }
      // The work follows the grain: a small part of the 24³ grid is looked at.
      EXPECT_LT(gc.examined, g.cell_count() / 4);
      std::printf("[ figures  ] %-7s %-18s cells with solid %zu, examined %zu of %zu, volume error %.2e\n",
                  shape.name.c_str(), corner_rule_name(rule), gc.cells.size(), gc.examined, g.cell_count(),
                  gc.volume / shape.volume - 1);
      // Volumes within 1 % (coarse level sets at 8 cells per diameter; the sphere test bounds the
      // fluid part of the error far tighter).
      EXPECT_NEAR(gc.volume / shape.volume, 1.0, 0.01);
    }
}

// The torus's centre of mass lies in its hole: from the centre cell alone the fill finds nothing
// (the paper's loop stops at a cell without solid), which is why the surface nodes seed it too.
TEST(SolidFraction, CentreOutsideTheSolidNeedsTheNodeSeeds) {
  const cfd::Grid g = box(8);
  const dem::System sys = test::one_grain(test::torus(0.45e-3, 0.18e-3, 0.02e-3),
                                          Eigen::Vector3d::Constant(1.5 * kDiameter), turned());
  SolidFractionOptions o;
  o.seed_from_nodes = false;
  SolidCoverage without(g, o);
  without.update(sys);
  EXPECT_EQ(without.grain(0).cells.size(), 0u);
  EXPECT_EQ(without.grain(0).examined, 1u);
  SolidCoverage with(g);
  with.update(sys);
  EXPECT_NEAR(with.grain(0).volume / sys.shapes[0].volume, 1.0, 0.01);
}

// A face's fraction is the solid fraction of its MAC control volume, the upper half of cell i−1
// and the lower half of cell i along its axis: the cell of a grid shifted by h/2 along that axis.
// With n even that grid's sub-cube corners are the same lattice points (computed from another
// origin, so equal to ~1e-16 m, hence 1e-12 rather than bit equality); every interior face
// with solid is listed, and no other.
TEST(SolidFraction, FaceFractionsAreTheStaggeredControlVolumes) {
  const cfd::Grid g = box(8);
  const dem::System sys = test::one_grain(peanut(0.3e-3, 0.35e-3, 0.02e-3),
                                          Eigen::Vector3d(1.52e-3, 1.47e-3, 1.56e-3), turned());
  for (CornerRule rule : {CornerRule::kCornerCount, CornerRule::kLevelSetWeighted}) {
    SCOPED_TRACE(corner_rule_name(rule));
    SolidFractionOptions o;
    o.rule = rule;
    SolidCoverage cov(g, o);
    cov.update(sys);
    std::map<std::array<int, 4>, double> listed;
    for (const FaceFraction& f : cov.grain(0).faces) listed[{f.axis, f.face[0], f.face[1], f.face[2]}] = f.fraction;
    std::size_t found = 0;
    for (int a = 0; a < 3; ++a) {
      cfd::Grid shifted = g;
      shifted.lo[a] -= 0.5 * g.spacing(a);
      shifted.hi[a] += 0.5 * g.spacing(a);
      shifted.cells[a] += 1;
      for (int k = 0; k < shifted.cells[2]; ++k)
        for (int j = 0; j < shifted.cells[1]; ++j)
          for (int i = 0; i < shifted.cells[0]; ++i) {
            const std::array<int, 3> face{i, j, k};
            if (face[a] == 0 || face[a] == g.cells[a]) continue;  // boundary faces are not imposed
            const double f = cell_solid_fraction(sys.shapes[0], sys.grains[0], shifted, face, o).fraction;
            const auto it = listed.find({a, i, j, k});
            if (f > 0) {
              ++found;
              ASSERT_NE(it, listed.end()) << "face " << a << " (" << i << ", " << j << ", " << k << ") not listed";
              EXPECT_NEAR(it->second, f, 1e-12);
            } else {
              EXPECT_TRUE(it == listed.end() || it->second < 1e-12);
            }
          }
    }
    EXPECT_EQ(found, listed.size());
  }
}

// The shortcut for provably uniform cells changes no bit of the result, and saves work.
TEST(SolidFraction, UniformCellShortcutIsExact) {
  for (int per_diameter : {4, 16}) {
    const cfd::Grid g = box(per_diameter);
    const dem::System sys = test::one_grain(test::sphere(kRadius, 200, 16),
                                            Eigen::Vector3d::Constant(1.5 * kDiameter) + g.spacing(0) * Eigen::Vector3d(0.2, 0.6, 0.9),
                                            turned());
    SolidFractionOptions fast, slow;
    slow.skip_uniform_cells = false;
    SolidCoverage a(g, fast), b(g, slow);
    a.update(sys);
    b.update(sys);
    ASSERT_EQ(a.grain(0).cells.size(), b.grain(0).cells.size());
    EXPECT_EQ(a.grain(0).examined, b.grain(0).examined);
    for (std::size_t m = 0; m < a.grain(0).cells.size(); ++m) {
      EXPECT_EQ(a.grain(0).cells[m].cell, b.grain(0).cells[m].cell);
      EXPECT_EQ(a.grain(0).cells[m].fraction, b.grain(0).cells[m].fraction);
      EXPECT_EQ(a.grain(0).cells[m].half, b.grain(0).cells[m].half);
    }
    ASSERT_EQ(a.grain(0).faces.size(), b.grain(0).faces.size());
    for (std::size_t m = 0; m < a.grain(0).faces.size(); ++m) EXPECT_EQ(a.grain(0).faces[m].fraction, b.grain(0).faces[m].fraction);
    EXPECT_EQ(a.grain(0).volume, b.grain(0).volume);
  }
}

// (c) A turned ellipsoid (semi-axes 0.6, 0.45, 0.3 mm through the levelset pipeline,
// make_ellipsoid at 24 voxels per diameter) covers the same volume as the unturned one within
// the discretisation error. The reference is the converged volume of the level set's own zero
// level (16 cells per equivalent diameter d_eq = 0.87 mm and 8 sub-cubes per cell edge; 16 × 16
// changes it by about 1e-4). Measured at the default 4 sub-cubes: at 8 cells per d_eq the four
// orientations lie −7.8e-4 … +1.9e-4 from it, at 16 cells per d_eq −3.2e-4 … +2.4e-4 (the
// sphere's lattice-placement scatter at those resolutions); bounds 2e-3 and 5e-4.
// The placement is checked too (a frame error such as R in place of Rᵀ would keep the volume):
// the solid's centroid is the grain's, and its second moment along the turned long axis R·x̂
// exceeds that along R·ẑ by a²/c² = 4 (within 10 % at this resolution).
// The level set's zero level itself encloses 0.35 % less than 4/3 π abc, which the shape's
// volume (the smoothed-Heaviside measure that make_ellipsoid preserves) matches to 1e-8: the
// trilinear interpolant of a sampled convex distance lies inside it. Asserted below 0.5 %.
TEST(SolidFraction, TurnedEllipsoidKeepsItsVolume) {
  const Eigen::Vector3d semi(0.6e-3, 0.45e-3, 0.3e-3);
  const dem::Shape shape = dem::to_dem_shape("ellipsoid", levelset::make_ellipsoid(semi, 24));
  const double exact = 4.0 / 3.0 * kPi * semi.prod();
  const double d_eq = 2 * std::cbrt(semi.prod());
  const double size = 3e-3;
  auto grid = [&](int per_diameter) {
    cfd::Grid g;
    const int n = static_cast<int>(std::lround(per_diameter * size / d_eq));
    g.cells = {n, n, n};
    g.hi = {size, size, size};
    return g;
  };
  const Eigen::Vector3d centre = Eigen::Vector3d::Constant(1.5e-3) + 1e-4 * Eigen::Vector3d(0.13, 0.58, 0.36);
  SolidFractionOptions fine;
  fine.subdivisions = 8;
  SolidCoverage reference(grid(16), fine);
  reference.update(test::one_grain(shape, centre));
  const double v_ref = reference.grain(0).volume;
  EXPECT_NEAR(v_ref / exact, 1.0, 5e-3);

  const std::vector<Eigen::Quaterniond> turns = {
      Eigen::Quaterniond::Identity(), turned(), Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 4, Eigen::Vector3d::UnitZ())),
      Eigen::Quaterniond(Eigen::AngleAxisd(1.9, Eigen::Vector3d(-1, 0.5, 2).normalized()))};
  for (auto [per_diameter, bound] : {std::pair<int, double>{8, 2e-3}, std::pair<int, double>{16, 5e-4}}) {
    const cfd::Grid g = grid(per_diameter);
    SolidCoverage cov(g);
    std::printf("[ figures  ] ellipsoid, %2d cells per d_eq: volume − converged level-set volume:", per_diameter);
    for (const auto& q : turns) {
      cov.update(test::one_grain(shape, centre, q));
      const GrainCoverage& gc = cov.grain(0);
      std::printf(" %+.2e", gc.volume / v_ref - 1);
      EXPECT_NEAR(gc.volume / v_ref, 1.0, bound);
      Eigen::Vector3d first = Eigen::Vector3d::Zero();
      double ma = 0, mc = 0;
      const Eigen::Matrix3d R = q.toRotationMatrix();
      for (const CellFraction& f : gc.cells) {
        const auto x = g.cell_centre(f.cell[0], f.cell[1], f.cell[2]);
        const Eigen::Vector3d r = Eigen::Vector3d(x[0], x[1], x[2]) - centre;
        first += f.fraction * g.cell_volume() * r;
        ma += f.fraction * std::pow(r.dot(R.col(0)), 2);
        mc += f.fraction * std::pow(r.dot(R.col(2)), 2);
      }
      EXPECT_LT((first / gc.volume).norm(), 0.02 * g.spacing(0));
      EXPECT_NEAR(ma / mc, 4.0, 0.4);
    }
    std::printf("  (converged level set vs 4/3 π abc: %+.2e)\n", v_ref / exact - 1);
  }
}

// Cells shared by overlapping grains: the total is clamped to 1, the raw sum is reported, and a
// second update forgets the first placement completely.
TEST(SolidFraction, OverlapIsClampedAndUpdatesForgetTheirPast) {
  const cfd::Grid g = box(8);
  dem::System sys = test::one_grain(test::sphere(kRadius, 200, 16), Eigen::Vector3d::Constant(1.5e-3));
  sys.grains.push_back(sys.grains[0]);
  sys.grains[1].position += Eigen::Vector3d(0.6e-3, 0, 0);  // 0.4 mm overlap
  SolidCoverage cov(g);
  cov.update(sys);
  EXPECT_GT(cov.max_cell_sum(), 1.0);
  for (double f : cov.cell_fractions()) {
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
  }
  // Move both grains far apart: nothing of the old coverage may remain.
  sys.grains[0].position = Eigen::Vector3d::Constant(0.6e-3);
  sys.grains[1].position = Eigen::Vector3d::Constant(2.4e-3);
  cov.update(sys);
  EXPECT_LE(cov.max_cell_sum(), 1.0);
  double total = 0;
  for (double f : cov.cell_fractions()) total += f;
  EXPECT_NEAR(total * g.cell_volume(), cov.grain(0).volume + cov.grain(1).volume, 1e-12 * kSphereVolume);
  const GrainCoverage& a = cov.grain(0);
  std::map<std::array<int, 4>, double> faces;
  for (const auto& gc : cov.grains())
    for (const FaceFraction& f : gc.faces) faces[{f.axis, f.face[0], f.face[1], f.face[2]}] += f.fraction;
  for (int axis = 0; axis < 3; ++axis)
    for (int k = 0; k <= g.cells[2]; ++k)
      for (int j = 0; j <= g.cells[1]; ++j)
        for (int i = 0; i <= g.cells[0]; ++i) {
          const std::array<int, 3> f{i, j, k};
          if (f[(axis + 1) % 3] == g.cells[(axis + 1) % 3] || f[(axis + 2) % 3] == g.cells[(axis + 2) % 3]) continue;
          const auto it = faces.find({axis, i, j, k});
          EXPECT_EQ(cov.face_sum(axis, i, j, k), it == faces.end() ? 0.0 : it->second);
        }
  EXPECT_GT(a.cells.size(), 0u);
}

// A grain that moved by less than reuse_tolerance cells keeps its coverage bit for bit; one that
// moved more (or turned: θ r_bound counts) gets it again, and with reuse off every update
// recomputes. The kept coverage differs from a fresh one by at most what the motion changes: the
// volume moves by at most (tolerance · h) × the surface area.
TEST(SolidFraction, GrainsThatBarelyMovedKeepTheirCoverage) {
  const cfd::Grid g = box(8);
  const double h = g.spacing(0);
  dem::System sys = test::one_grain(test::sphere(kRadius, 200, 16), Eigen::Vector3d::Constant(1.5e-3));
  sys.grains.push_back(sys.grains[0]);
  sys.grains[1].position += Eigen::Vector3d(1.2e-3, 0, 0);
  SolidCoverage cov(g);
  cov.update(sys);
  EXPECT_EQ(cov.recomputed(), 2u);
  const GrainCoverage before = cov.grain(0);
  sys.grains[0].position.x() += 0.004 * h;  // below the default 0.01 cells
  sys.grains[1].position.x() += 0.3 * h;    // above
  cov.update(sys);
  EXPECT_EQ(cov.recomputed(), 1u);
  ASSERT_EQ(cov.grain(0).cells.size(), before.cells.size());
  for (std::size_t c = 0; c < before.cells.size(); ++c) EXPECT_EQ(cov.grain(0).cells[c].fraction, before.cells[c].fraction);
  SolidCoverage fresh(g);
  fresh.update(sys);
  const double area = 4 * kPi * kRadius * kRadius;
  EXPECT_NEAR(cov.grain(0).volume, fresh.grain(0).volume, 0.01 * h * area);
  EXPECT_EQ(cov.grain(1).volume, fresh.grain(1).volume);
  // A turn of 0.02 rad moves the surface of a 0.5 mm sphere by 10 µm at its bounding radius: redone.
  sys.grains[0].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ())) * sys.grains[0].orientation;
  cov.update(sys);
  EXPECT_EQ(cov.recomputed(), 1u);
  SolidFractionOptions off;
  off.reuse_tolerance = 0;
  SolidCoverage every(g, off);
  every.update(sys);
  every.update(sys);
  EXPECT_EQ(every.recomputed(), 2u);
}

// Bad input is refused with the reason; numerical trouble names the grain.
TEST(SolidFraction, RefusesBadInput) {
  const cfd::Grid g = box(4);
  SolidFractionOptions o;
  o.subdivisions = 3;
  EXPECT_THROW(SolidCoverage(g, o), ConfigError);
  o.subdivisions = 0;
  EXPECT_THROW(o.check(), ConfigError);
  o.subdivisions = 66;
  EXPECT_THROW(o.check(), ConfigError);
  cfd::Grid flat = g;
  flat.hi[1] = flat.lo[1];
  EXPECT_THROW(SolidCoverage{flat}, ConfigError);
  cfd::Grid none = g;
  none.cells[2] = 0;
  EXPECT_THROW(SolidCoverage{none}, ConfigError);
  EXPECT_THROW(parse_corner_rule("corner-count", "scene.coupling.rule"), ConfigError);
  EXPECT_EQ(parse_corner_rule("level_set_weighted", "x"), CornerRule::kLevelSetWeighted);

  SolidCoverage cov(g);
  dem::System sys = test::one_grain(test::sphere(kRadius, 100, 8), Eigen::Vector3d::Constant(1.5e-3));
  sys.grains[0].position.x() = 4e-3;  // outside the 3 mm box
  try {
    cov.update(sys);
    FAIL() << "no error for a grain outside the box";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("grain 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside the fluid box"), std::string::npos) << e.what();
  }
  sys.grains[0].position.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(cov.update(sys), NumericalError);
  sys.grains[0].position.x() = 1.5e-3;
  sys.grains[0].shape = 3;
  EXPECT_THROW(cov.update(sys), ConfigError);
  sys.grains[0].shape = 0;
  EXPECT_THROW(cell_solid_fraction(sys.shapes[0], sys.grains[0], g, {12, 0, 0}), ConfigError);

  // A level set holding a NaN: update() checks every sample of a shape the first time it sees it
  // and names the shape; the per-cell evaluation names the grain's corner.
  std::vector<float> v = sys.shapes[0].phi.values();
  v[v.size() / 2] = std::numeric_limits<float>::quiet_NaN();  // node (11, 11, 11): the body origin
  const levelset::Grid& p = sys.shapes[0].phi;
  sys.shapes[0].phi = levelset::Grid(p.origin(), p.spacing(), p.dims(), v);
  for (bool skip : {true, false}) {
    SolidFractionOptions so;
    so.skip_uniform_cells = skip;
    SolidCoverage c(g, so);
    try {
      c.update(sys);
      FAIL() << "no error for a NaN in the level set";
    } catch (const NumericalError& e) {
      EXPECT_NE(std::string(e.what()).find("shape 'sphere'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
    }
  }
  try {
    cell_solid_fraction(sys.shapes[0], sys.grains[0], g, {6, 6, 6});
    FAIL() << "no error for a NaN in the level set";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}
