// The distributed Poisson solver (poisson_mpi.hpp; issue 8), run under `mpirun -n 2` (label mpi):
// on every closure it supports, each rank's slab of φ equals the serial "fft" solver's φ (which
// test_poisson.cpp checks against the operator) to 1e-12 of max|φ| — the round-off of transforms
// planned over other stacks of planes, ~1e-15 per operation, with a wide margin and still far
// below any discretisation error; grids whose z planes or modes do not split evenly over the
// ranks; a periodic z is refused. Each rank solves the whole problem serially beside.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>

#include "idem/cfd/poisson.hpp"
#include "idem/cfd/poisson_mpi.hpp"
#include "idem/core/error.hpp"
#include "idem/core/mpi_env.hpp"
#include "idem/core/random.hpp"

using namespace idem;
using namespace idem::cfd;

namespace {

Grid make_grid(std::array<int, 3> cells) {
  Grid g;
  g.cells = cells;
  g.lo = {0.0, -1.0, 0.5};
  g.hi = {1.3, 0.2, 2.0};  // unequal spacings on purpose
  return g;
}

struct Case {
  std::array<int, 3> cells;
  std::array<PoissonAxis, 3> axes;
  const char* name;
};

// max |φ_rank − φ_serial| / max |φ_serial| over this rank's slab, and whether every value is the same bits.
void check(const Case& c) {
  SCOPED_TRACE(c.name);
  const Grid g = make_grid(c.cells);
  auto serial = PoissonSolver::create("fft", g, c.axes);
  const std::size_t n = g.cell_count(), plane = static_cast<std::size_t>(c.cells[0]) * c.cells[1];
  Rng r(17);
  std::vector<double> b(n);
  double mean = 0;
  for (auto& x : b) mean += (x = r.uniform(-1, 1));
  if (serial->singular())
    for (auto& x : b) x -= mean / n;
  std::copy(b.begin(), b.end(), serial->rhs());
  serial->solve();
  const std::vector<double> phi(serial->rhs(), serial->rhs() + n);

  MpiFftPoisson dist(g, c.axes);
  EXPECT_EQ(dist.singular(), serial->singular());
  const std::size_t first = static_cast<std::size_t>(dist.z0()) * plane, count = dist.nz_local() * plane;
  std::copy(b.begin() + first, b.begin() + first + count, dist.rhs());
  dist.solve();
  double scale = 0, err = 0;
  bool same = true;
  for (double x : phi) scale = std::max(scale, std::fabs(x));
  for (std::size_t m = 0; m < count; ++m) {
    err = std::max(err, std::fabs(dist.rhs()[m] - phi[first + m]));
    same = same && dist.rhs()[m] == phi[first + m];
  }
  int planes = dist.nz_local(), total = 0;
  MPI_Allreduce(&planes, &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_EQ(total, c.cells[2]) << "the slabs cover every plane once";
  EXPECT_LE(err, 1e-12 * scale) << "planes " << dist.z0() << "+" << dist.nz_local();
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  std::printf("[ figures  ] rank %d, %s: planes %d-%d, max |Δφ|/max|φ| %.2e%s\n", rank, c.name, dist.z0(),
              dist.z0() + dist.nz_local() - 1, scale > 0 ? err / scale : 0.0, same ? " (bit for bit)" : "");
}

TEST(MpiFftPoisson, MatchesTheSerialSolverOnEveryClosure) {
  using A = PoissonAxis;
  const Case cases[] = {
      {{12, 5, 9}, {A::kNeumannNeumann, A::kNeumannNeumann, A::kNeumannNeumann}, "walls everywhere (singular)"},
      {{8, 6, 7}, {A::kPeriodic, A::kNeumannNeumann, A::kNeumannDirichlet}, "periodic x, outlet on top"},
      {{7, 1, 10}, {A::kNeumannNeumann, A::kNeumannNeumann, A::kNeumannNeumann}, "one cell along y"},
      {{6, 4, 3}, {A::kDirichletDirichlet, A::kPeriodic, A::kDirichletNeumann}, "three planes"},
      {{5, 3, 11}, {A::kNeumannDirichlet, A::kDirichletNeumann, A::kDirichletDirichlet}, "odd sizes, Dirichlet z"},
  };
  for (const Case& c : cases) check(c);
}

TEST(MpiFftPoisson, RefusesAPeriodicZ) {
  using A = PoissonAxis;
  EXPECT_THROW(MpiFftPoisson(make_grid({4, 4, 4}), {A::kNeumannNeumann, A::kNeumannNeumann, A::kPeriodic}),
               ConfigError);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  mpi::Environment env(true);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) ::testing::GTEST_FLAG(output) = "";
  const int failed = RUN_ALL_TESTS();
  int any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
  return any ? 1 : 0;
}
