// Rigid-body velocity on the covered MAC faces (paper eqs. 22–23; the blend and the weights are
// stated in the header).
#include "idem/coupling/rigid_velocity.hpp"

#include <mpi.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "idem/cfd/solver.hpp"
#include "idem/core/error.hpp"
#include "idem/core/mpi_env.hpp"
#include "idem/core/strings.hpp"

namespace idem::coupling {

const config::Choices<Imposition>& impositions() {
  static const config::Choices<Imposition> table{
      {Imposition::kThreshold, "threshold", "faces at least `threshold` solid move with the grain"},
      {Imposition::kInterpolated, "interpolated", "rigid inside, linear reconstruction from the surface outside"},
      {Imposition::kBlend, "blend",
       "every covered face by its solid fraction (grows the grain by up to h/2 over many steps)"},
  };
  return table;
}

const char* imposition_name(Imposition rule) { return impositions().name(rule).c_str(); }

Imposition parse_imposition(const std::string& name, const std::string& where) {
  return impositions().parse(name, where);
}

Eigen::Vector3d face_position(const cfd::Grid& grid, int axis, const std::array<int, 3>& face) {
  const auto x = grid.face_centre(axis, face[0], face[1], face[2]);
  return {x[0], x[1], x[2]};
}

void check_fields(const SolidCoverage& coverage, const ConstFaceVelocities& u, const char* what) {
  const auto& n = coverage.grid().cells;
  for (int a = 0; a < 3; ++a) {
    if (!u[a]) throw ConfigError(cat("coupling: ", what, ": velocity component ", a, " is missing"));
    // The padded layout spans indices −1 … n + 1 on every axis (cfd/grid.hpp), along z those of
    // the field's window (a rank's slab).
    const int kb = u[a]->k_begin(), ke = u[a]->k_end();
    if (u[a]->size() == 0 || kb < 0 || ke > n[2] || u[a]->index(-1, -1, kb - 1) != 0 ||
        u[a]->index(n[0] + 1, n[1] + 1, ke + 1) != static_cast<std::ptrdiff_t>(u[a]->size()) - 1)
      throw ConfigError(cat("coupling: ", what, ": velocity component ", a, " is not laid out for the fluid grid of ",
                            n[0], " x ", n[1], " x ", n[2], " cells"));
  }
}

void check_grains(const SolidCoverage& coverage, const dem::System& system) {
  if (coverage.grain_count() != system.grains.size())
    throw ConfigError(cat("coupling: the solid fraction holds ", coverage.grain_count(), " grains, the system ",
                          system.grains.size(), ": update the coverage with this system first"));
}

void check_same_grid(const cfd::Grid& a, const cfd::Grid& b) {
  if (a.cells != b.cells || a.lo != b.lo || a.hi != b.hi)
    throw ConfigError(cat("coupling: the solid fraction's grid (", a.cells[0], " x ", a.cells[1], " x ", a.cells[2],
                          " cells) is not the fluid's (", b.cells[0], " x ", b.cells[1], " x ", b.cells[2],
                          " cells, or another box)"));
}

namespace {

// The imposition; before(g, m): û at face m of grain g; owned(f): this process holds face f (it
// writes only those).
template <class Before, class Owned>
std::vector<MomentumExchange> impose(const SolidCoverage& coverage, const dem::System& system, const FaceVelocities& u,
                                     double density, Imposition rule, double threshold, const Before& before_value,
                                     const Owned& owned) {
  if (rule == Imposition::kInterpolated)
    throw ConfigError("coupling: the interpolated imposition needs the grains' level sets at the faces: use "
                      "InterpolatedImposition (interpolated_velocity.hpp)");
  check_fields(coverage, {u[0], u[1], u[2]}, "rigid-velocity imposition");
  check_grains(coverage, system);
  if (!(density > 0) || !std::isfinite(density))
    throw ConfigError(cat("coupling: the fluid density must be > 0 kg/m³, got ", density));
  if (!(threshold > 0 && threshold <= 1))
    throw ConfigError(cat("coupling: the imposition threshold must be in (0, 1], got ", threshold));
  const cfd::Grid& grid = coverage.grid();
  const double volume = grid.cell_volume();
  const std::size_t count = system.grains.size();

  // Pass 1, in parallel: every grain's increments, all read from the untouched û.
  std::vector<std::vector<double>> increments(count);
  std::vector<MomentumExchange> exchange(count);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1), [&](const auto& r) {
    for (std::size_t g = r.begin(); g != r.end(); ++g) {
      const dem::Grain& grain = system.grains[g];
      if (!grain.velocity.allFinite() || !grain.angular_velocity.allFinite())
        throw NumericalError(cat("coupling: grain ", g, " has a non-finite velocity (", grain.velocity.transpose(),
                                 " m/s) or angular velocity (", grain.angular_velocity.transpose(), " rad/s)"));
      const auto& faces = coverage.grain(g).faces;
      std::vector<double>& inc = increments[g];
      inc.resize(faces.size());
      MomentumExchange& ex = exchange[g];
      for (std::size_t m = 0; m < faces.size(); ++m) {
        const FaceFraction& f = faces[m];
        const double before = before_value(g, m);
        if (!std::isfinite(before))
          throw NumericalError(cat("coupling: the fluid velocity component ", f.axis, " at face (", f.face[0], ", ",
                                   f.face[1], ", ", f.face[2], "), covered by grain ", g, ", is ", before,
                                   " (not finite) before the rigid-body velocity is imposed"));
        const Eigen::Vector3d x = face_position(grid, f.axis, f.face);
        const double up = rigid_velocity(grain, x)[f.axis];
        const double w =
            imposition_weight(rule, f.fraction, coverage.face_sum(f.axis, f.face[0], f.face[1], f.face[2]), threshold);
        const double d = w * (up - before);
        inc[m] = d;
        Eigen::Vector3d e = Eigen::Vector3d::Zero();
        e[f.axis] = density * volume * d;
        ex.momentum += e;
        ex.angular_momentum += (x - grain.position).cross(e);
      }
    }
  });
  // Pass 2, in grain order: shared faces receive every grain's increment (u = û + Σ_g w_g (u_p,g − û)).
  for (std::size_t g = 0; g < count; ++g) {
    const auto& faces = coverage.grain(g).faces;
    for (std::size_t m = 0; m < faces.size(); ++m) {
      const FaceFraction& f = faces[m];
      if (owned(f)) (*u[f.axis])(f.face[0], f.face[1], f.face[2]) += increments[g][m];
    }
  }
  return exchange;
}

// û on every grain's covered faces, [grain][face], on every rank of a distributed solver: each
// rank packs the faces of its own planes in list order, one MPI_Allgatherv, and each rank unpacks
// them by the same ownership (the coverage is the same on every rank).
std::vector<std::vector<double>> gather_covered_faces(const SolidCoverage& coverage, const cfd::FluidSolver& solver) {
  const int ranks = solver.ranks(), rank = solver.rank();
  const int nz = solver.grid().cells[2];
  std::vector<int> begins(ranks);
  const int mine_begin = solver.plane_begin();
  MPI_Allgather(&mine_begin, 1, MPI_INT, begins.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::vector<int> owner(nz + 2, ranks - 1);  // plane k (a covered face has 0 < k < n_z along its axis)
  for (int r = 0; r < ranks; ++r)
    for (int k = begins[r]; k < (r + 1 < ranks ? begins[r + 1] : nz + 1); ++k) owner[k] = r;
  std::vector<int> counts(ranks, 0);
  std::vector<double> mine;
  for (std::size_t g = 0; g < coverage.grain_count(); ++g)
    for (const FaceFraction& f : coverage.grain(g).faces) {
      const int r = owner[f.face[2]];
      ++counts[r];
      if (r == rank) mine.push_back(solver.velocity(f.axis)(f.face[0], f.face[1], f.face[2]));
    }
  std::vector<int> offsets(ranks, 0);  // where each rank's faces start in the gathered list
  for (int r = 1; r < ranks; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  const std::vector<double> all = mpi::gather_ranks(mine.data(), mine.size(), true, &counts);  // counts known here
  std::vector<std::vector<double>> out(coverage.grain_count());
  std::vector<int> cursor = offsets;
  for (std::size_t g = 0; g < coverage.grain_count(); ++g) {
    const auto& faces = coverage.grain(g).faces;
    out[g].resize(faces.size());
    for (std::size_t m = 0; m < faces.size(); ++m) out[g][m] = all[cursor[owner[faces[m].face[2]]]++];
  }
  return out;
}

}  // namespace

std::vector<MomentumExchange> impose_rigid_velocity(const SolidCoverage& coverage, const dem::System& system,
                                                    const FaceVelocities& u, double density, Imposition rule,
                                                    double threshold) {
  check_fields(coverage, {u[0], u[1], u[2]}, "rigid-velocity imposition");
  const int kb = u[0]->k_begin(), ke = u[0]->k_end();
  if (kb != 0 || ke != coverage.grid().cells[2])
    throw ConfigError("coupling: rigid-velocity imposition: the fields are one rank's slab; impose through the solver");
  return impose(
      coverage, system, u, density, rule, threshold,
      [&](std::size_t g, std::size_t m) {
        const FaceFraction& f = coverage.grain(g).faces[m];
        return (*u[f.axis])(f.face[0], f.face[1], f.face[2]);
      },
      [](const FaceFraction&) { return true; });
}

std::vector<MomentumExchange> impose_rigid_velocity(const SolidCoverage& coverage, const dem::System& system,
                                                    cfd::FluidSolver& solver, Imposition rule, double threshold) {
  check_same_grid(coverage.grid(), solver.grid());
  const FaceVelocities u{&solver.velocity(0), &solver.velocity(1), &solver.velocity(2)};
  if (!solver.distributed())
    return impose_rigid_velocity(coverage, system, u, solver.options().density, rule, threshold);
  // Distributed (cfd/solver.hpp): every rank computes every grain's increments and exchange from
  // the same û, in the serial order, so the exchange is the serial one on every rank; each writes
  // the faces of its own planes.
  check_fields(coverage, {u[0], u[1], u[2]}, "rigid-velocity imposition");
  const std::vector<std::vector<double>> before = gather_covered_faces(coverage, solver);
  const int kb = solver.plane_begin(), ke = solver.plane_end();
  return impose(
      coverage, system, u, solver.options().density, rule, threshold,
      [&](std::size_t g, std::size_t m) { return before[g][m]; },
      [&](const FaceFraction& f) { return f.face[2] >= kb && f.face[2] < ke; });
}

}  // namespace idem::coupling
