// Rigid-body velocity on the covered MAC faces (paper eqs. 22–23; the blend and the weights are
// stated in the header).
#include "idem/coupling/rigid_velocity.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "idem/cfd/solver.hpp"
#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::coupling {

const char* imposition_name(Imposition rule) {
  switch (rule) {
    case Imposition::kBlend: return "blend";
    case Imposition::kThreshold: return "threshold";
    case Imposition::kInterpolated: return "interpolated";
  }
  return "?";
}

Imposition parse_imposition(const std::string& name, const std::string& where) {
  const std::vector<std::string> names = {"blend", "threshold", "interpolated"};
  if (name == names[0]) return Imposition::kBlend;
  if (name == names[1]) return Imposition::kThreshold;
  if (name == names[2]) return Imposition::kInterpolated;
  throw ConfigError(cat(where, ": unknown imposition '", name, "' (valid: ", join(names), ")", did_you_mean(name, names)));
}

Eigen::Vector3d face_position(const cfd::Grid& grid, int axis, const std::array<int, 3>& face) {
  const auto x = grid.face_centre(axis, face[0], face[1], face[2]);
  return {x[0], x[1], x[2]};
}

void check_fields(const SolidCoverage& coverage, const ConstFaceVelocities& u, const char* what) {
  const auto& n = coverage.grid().cells;
  for (int a = 0; a < 3; ++a) {
    if (!u[a]) throw ConfigError(cat("coupling: ", what, ": velocity component ", a, " is missing"));
    // The padded layout spans indices −1 … n + 1 on every axis (cfd/grid.hpp).
    if (u[a]->size() == 0 || u[a]->index(-1, -1, -1) != 0 ||
        u[a]->index(n[0] + 1, n[1] + 1, n[2] + 1) != static_cast<std::ptrdiff_t>(u[a]->size()) - 1)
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

std::vector<MomentumExchange> impose_rigid_velocity(const SolidCoverage& coverage, const dem::System& system,
                                                    const FaceVelocities& u, double density, Imposition rule,
                                                    double threshold) {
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
        const double before = (*u[f.axis])(f.face[0], f.face[1], f.face[2]);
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
      (*u[f.axis])(f.face[0], f.face[1], f.face[2]) += increments[g][m];
    }
  }
  return exchange;
}

std::vector<MomentumExchange> impose_rigid_velocity(const SolidCoverage& coverage, const dem::System& system,
                                                    cfd::FluidSolver& solver, Imposition rule, double threshold) {
  check_same_grid(coverage.grid(), solver.grid());
  return impose_rigid_velocity(coverage, system, {&solver.velocity(0), &solver.velocity(1), &solver.velocity(2)},
                               solver.options().density, rule, threshold);
}

}  // namespace idem::coupling
