// The pressure Poisson solvers against the operator they invert: for every per-axis closure
// (periodic, Neumann/Dirichlet at either face) and one-cell axes, L φ must give back b to
// round-off, and the FFT and CG solvers must agree.
#include <gtest/gtest.h>

#include <cmath>

#include "idem/cfd/poisson.hpp"
#include "idem/core/random.hpp"

using namespace idem;
using namespace idem::cfd;

namespace {

const PoissonAxis kAll[] = {PoissonAxis::kPeriodic, PoissonAxis::kNeumannNeumann, PoissonAxis::kDirichletDirichlet,
                            PoissonAxis::kNeumannDirichlet, PoissonAxis::kDirichletNeumann};

Grid make_grid(std::array<int, 3> cells) {
  Grid g;
  g.cells = cells;
  g.lo = {0.0, -1.0, 0.5};
  g.hi = {1.3, 0.2, 2.0};  // unequal spacings on purpose
  return g;
}

// Random right-hand side; zero mean when the operator is singular (the compatibility that the
// solver's boundary-flux check guarantees in a run).
std::vector<double> random_rhs(std::size_t n, bool zero_mean, std::uint64_t seed) {
  Rng r(seed);
  std::vector<double> b(n);
  double mean = 0;
  for (auto& x : b) {
    x = r.uniform(-1, 1);
    mean += x;
  }
  if (zero_mean)
    for (auto& x : b) x -= mean / n;
  return b;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

// Solves with `kind` and returns max|L φ − b| / max|b|.
double residual(const std::string& kind, const Grid& g, const std::array<PoissonAxis, 3>& axes, std::uint64_t seed,
                std::vector<double>* phi_out = nullptr) {
  auto solver = PoissonSolver::create(kind, g, axes, "estimate", 1e-13);
  const std::size_t n = g.cell_count();
  const auto b = random_rhs(n, solver->singular(), seed);
  std::copy(b.begin(), b.end(), solver->rhs());
  solver->solve();
  std::vector<double> phi(solver->rhs(), solver->rhs() + n), lphi(n);
  apply_laplacian(g, axes, phi.data(), lphi.data());
  for (std::size_t m = 0; m < n; ++m) lphi[m] -= b[m];
  if (phi_out) *phi_out = phi;
  return max_abs(lphi) / max_abs(b);
}

}  // namespace

// Every combination of closures on three axes, on a small grid with unequal spacings. The FFT
// solve is exact arithmetic up to round-off: the residual relative to b is a few ulps times
// the condition number (≈ (n/π)² ≈ 10 here), so 1e-11 leaves two orders of margin.
// Both direct solvers: "fft" (transforms in x, y and the tridiagonal solve in z) and "fft3".
TEST(FftPoisson, InvertsTheLaplacianForEveryClosure) {
  const Grid g = make_grid({6, 5, 7});
  int combos = 0;
  for (const char* kind : {"fft", "fft3"})
    for (auto ax : kAll)
      for (auto ay : kAll)
        for (auto az : kAll) {
          const double r = residual(kind, g, {ax, ay, az}, 1000 + combos);
          EXPECT_LT(r, 1e-11) << kind << " closures " << int(ax) << int(ay) << int(az);
          ++combos;
        }
  EXPECT_EQ(combos, 250);
}

// One-cell axes are left out of the transform and keep their own eigenvalue (0 for periodic
// and Neumann pairs, −2/h² and −4/h² with Dirichlet faces): the quasi-2D runs rely on it.
TEST(FftPoisson, OneCellAxes) {
  for (auto ay : kAll) {
    const Grid g = make_grid({8, 1, 6});
    EXPECT_LT(residual("fft", g, {PoissonAxis::kNeumannNeumann, ay, PoissonAxis::kNeumannDirichlet}, 7), 1e-11);
    EXPECT_LT(residual("fft", g, {PoissonAxis::kNeumannNeumann, ay, PoissonAxis::kNeumannNeumann}, 8), 1e-11);
    EXPECT_LT(residual("fft3", g, {ay, PoissonAxis::kPeriodic, ay}, 8), 1e-11);
    const Grid gz = make_grid({1, 1, 9});  // z alone: no transform, the tridiagonal solve only
    EXPECT_LT(residual("fft", gz, {ay, ay, PoissonAxis::kNeumannNeumann}, 10), 1e-11);
    // A single cell: φ = b/λ, or φ = 0 when the operator is singular (b then has zero mean,
    // i.e. is zero).
    const Grid g1 = make_grid({1, 1, 1});
    if (ay != PoissonAxis::kPeriodic && ay != PoissonAxis::kNeumannNeumann) {
      EXPECT_LT(residual("fft", g1, {ay, ay, ay}, 9), 1e-12);
      EXPECT_LT(residual("fft3", g1, {ay, ay, ay}, 9), 1e-12);
    }
  }
}

// A larger, realistic grid (the cavity's closures), where a wrong eigenvalue or scale would
// show at once.
TEST(FftPoisson, CavityGrid) {
  const Grid g = make_grid({64, 1, 48});
  for (const char* kind : {"fft", "fft3"})
    EXPECT_LT(residual(kind, g, {PoissonAxis::kNeumannNeumann, PoissonAxis::kPeriodic, PoissonAxis::kNeumannNeumann}, 3),
              1e-10);
}

// The two solvers agree: CG to a relative residual of 1e-13 against the direct solve. The
// solution difference is bounded by the residual times the condition number (≈ 30 here).
TEST(CgPoisson, AgreesWithFft) {
  for (const Grid& g : {make_grid({12, 6, 10}), make_grid({32, 1, 32})})
  for (auto axes : {std::array<PoissonAxis, 3>{PoissonAxis::kNeumannNeumann, PoissonAxis::kPeriodic, PoissonAxis::kNeumannNeumann},
                    std::array<PoissonAxis, 3>{PoissonAxis::kDirichletNeumann, PoissonAxis::kPeriodic, PoissonAxis::kNeumannNeumann},
                    std::array<PoissonAxis, 3>{PoissonAxis::kPeriodic, PoissonAxis::kPeriodic, PoissonAxis::kPeriodic}}) {
    std::vector<double> a, b;
    EXPECT_LT(residual("fft", g, axes, 42, &a), 1e-11);
    EXPECT_LT(residual("cg", g, axes, 42, &b), 1e-11);
    double d = 0;
    for (std::size_t m = 0; m < a.size(); ++m) d = std::max(d, std::fabs(a[m] - b[m]));
    EXPECT_LT(d / max_abs(a), 1e-9);
  }
}

TEST(PoissonAxes, FromFaceTypes) {
  Boundaries b;
  b[face_index(0, 0)].type = BoundaryType::kWall;
  b[face_index(0, 1)].type = BoundaryType::kOutlet;
  b[face_index(1, 0)].type = b[face_index(1, 1)].type = BoundaryType::kPeriodic;
  b[face_index(2, 0)].type = BoundaryType::kOutlet;
  b[face_index(2, 1)].type = BoundaryType::kSlip;
  const auto axes = poisson_axes(b);
  EXPECT_EQ(axes[0], PoissonAxis::kNeumannDirichlet);
  EXPECT_EQ(axes[1], PoissonAxis::kPeriodic);
  EXPECT_EQ(axes[2], PoissonAxis::kDirichletNeumann);
}
